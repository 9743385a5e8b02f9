# abt-embed: the solver called from inside a host's own fixed-rate control
# loop, with a deadline per cycle and an operator thread that can stop planning.
# The operator runs on a std::jthread, hence Threads.
find_package(Threads REQUIRED)

add_executable(abt-embed main.cpp)
target_link_libraries(abt-embed PRIVATE abt::core abt_warnings abt_sanitize Threads::Threads)
