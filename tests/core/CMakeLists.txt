abt_add_gtest(NAME abt_core_tests
  SOURCES random_test.cpp state_pool_test.cpp format_test.cpp solver_test.cpp simulate_test.cpp
    change_test.cpp names_test.cpp
  LIBS abt::core
  LABELS core)
