# Compile-time diagnostics: a model that lacks a required member must be
# rejected with abt's own static_assert message, not a page of template errors.
#
# Each check is a pair of CTest tests over one source file: the file as it is
# must fail to compile with the expected message, and the same file with the
# missing member switched on (-DABT_WITH_<MEMBER>) must compile. The positive
# control shows that the failure comes from the missing member and not from a
# typo or a broken header.

if(NOT CMAKE_CXX_COMPILER_ID MATCHES "GNU|Clang")
  message(STATUS "abt: compile-fail tests need GCC or Clang; skipped for ${CMAKE_CXX_COMPILER_ID}")
  return()
endif()

set(_abt_syntax_check
  "${CMAKE_CXX_COMPILER}" -std=c++20 -fsyntax-only
  "-I${PROJECT_SOURCE_DIR}/include")

# abt_add_compile_fail(<name> <source> <define> <regex>)
function(abt_add_compile_fail name source define regex)
  set(src "${CMAKE_CURRENT_SOURCE_DIR}/${source}")
  add_test(NAME compile_fail.${name}
    COMMAND ${_abt_syntax_check} "${src}")
  set_tests_properties(compile_fail.${name} PROPERTIES
    PASS_REGULAR_EXPRESSION "${regex}"
    LABELS "core;compile_fail")
  add_test(NAME compile_fail.${name}.control
    COMMAND ${_abt_syntax_check} -D${define} "${src}")
  set_tests_properties(compile_fail.${name}.control PROPERTIES
    LABELS "core;compile_fail")
endfunction()

abt_add_compile_fail(missing_step missing_step.cpp ABT_WITH_STEP
  "abt: a model needs `abt::Step")

abt_add_compile_fail(changes_unsupported changes_unsupported.cpp ABT_WITH_CHANGES
  "abt: changes need `void apply_change")
