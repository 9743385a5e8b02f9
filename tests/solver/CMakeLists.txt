# The solver on the classic problems: an oracle test against the exact Tiger
# policy, determinism across builds, and statistical checks of the returns at
# fixed seeds and budgets.
abt_add_gtest(NAME abt_solver_tests
  SOURCES tiger_oracle_test.cpp determinism_test.cpp
  LIBS abt::core abt::classic)
abt_add_gtest(NAME abt_solver_quality_tests
  SOURCES quality_test.cpp
  LIBS abt::core abt::classic
  LABELS slow)
