# The examples are part of the documentation: build them and run them.
if(TARGET abt-quickstart)
  add_test(NAME examples.quickstart COMMAND abt-quickstart)
  set_tests_properties(examples.quickstart PROPERTIES
    PASS_REGULAR_EXPRESSION "(escaped|fell in the pit), total reward")
endif()
