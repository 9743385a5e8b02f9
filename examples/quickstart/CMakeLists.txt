add_executable(abt-quickstart main.cpp)
target_link_libraries(abt-quickstart PRIVATE abt::core abt_warnings abt_sanitize)
