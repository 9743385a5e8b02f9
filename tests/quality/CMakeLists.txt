# The quality of the solver's answers on the classic problems: an oracle test
# against the exact Tiger policy, determinism across builds (fingerprints of
# whole runs), and statistical checks of the returns at fixed seeds and
# budgets (slow).
abt_add_gtest(NAME abt_quality_tests
  SOURCES tiger_oracle_test.cpp determinism_test.cpp
  LIBS abt::core abt::classic
  LABELS core)
abt_add_gtest(NAME abt_quality_slow_tests
  SOURCES quality_test.cpp
  LIBS abt::core abt::classic
  LABELS core slow)
