# sar-mission: the mission simulator's command line (run, evaluate, plan).
# It uses abt_bench_support for the progress bar and CLI11 for the options.
find_package(CLI11 CONFIG REQUIRED)
add_executable(sar-mission main.cpp)
target_link_libraries(sar-mission PRIVATE abt::sar_sim abt_bench_support CLI11::CLI11
                                          abt_warnings abt_sanitize)
