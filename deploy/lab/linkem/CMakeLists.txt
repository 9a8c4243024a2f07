# pilcfd-linkem: the namespace lab's userspace link emulator (delay, jitter,
# loss, cut on one host's link, for kernels without sch_netem), and its
# impairment model as a plain library, tested alone (tests/lab_faults/).
add_library(pilcfd_linkem_model STATIC model/impairment.cpp)
target_include_directories(pilcfd_linkem_model PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/model)
target_link_libraries(pilcfd_linkem_model PRIVATE pilcfd_warnings)
add_executable(pilcfd-linkem linkem.cpp)
target_link_libraries(pilcfd-linkem PRIVATE pilcfd_linkem_model pilcfd_common pilcfd_warnings)
