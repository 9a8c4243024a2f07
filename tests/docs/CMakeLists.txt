# Every project path a doc or a comment names exists, and every Markdown link
# resolves (a fresh clone must be understood without anything outside it).
add_test(NAME docs.references_exist COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/check_references.py ${PROJECT_SOURCE_DIR})
set_tests_properties(docs.references_exist PROPERTIES LABELS unit TIMEOUT 60)
