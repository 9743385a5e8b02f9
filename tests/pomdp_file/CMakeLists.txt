# abt::pomdp_file: the tabular model, the .pomdp and .pomdpx readers and the
# writer, on hand-written snippets of every form and on the copied corpus
# (tests/data/pomdp, with its provenance in SOURCES.tsv).

abt_add_gtest(NAME abt_pomdp_file_tests
  SOURCES
    tabular_model_test.cpp
    pomdp_reader_test.cpp
    pomdp_corpus_test.cpp
    pomdpx_test.cpp
    round_trip_test.cpp
    file_text_test.cpp
  LIBS abt::pomdp_file GTest::gmock
  LABELS pomdp_file)
target_include_directories(abt_pomdp_file_tests PRIVATE "${CMAKE_CURRENT_SOURCE_DIR}/..")
target_compile_definitions(abt_pomdp_file_tests PRIVATE
  ABT_POMDP_DATA_DIR="${PROJECT_SOURCE_DIR}/tests/data/pomdp")
