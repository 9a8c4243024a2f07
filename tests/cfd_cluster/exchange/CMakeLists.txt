# The exchange (cfd_cluster/exchange/), plain: its packing, checks and files,
# and the search cylinder it carries.
pilcfd_add_gtest(NAME test_cfd_exchange SOURCES exchange_test.cpp LIBS pilcfd::cfd_exchange LABELS unit)
target_compile_definitions(test_cfd_exchange PRIVATE ${CFD_TEST_DEFS})
