# sar-mission: the mission simulator's command line (run, evaluate, plan).
# It uses abt::support for the progress bar and the numbers it prints, and
# CLI11 for the options.
find_package(CLI11 CONFIG REQUIRED)
add_executable(sar-mission main.cpp)
target_link_libraries(sar-mission PRIVATE abt::sar_sim abt::support CLI11::CLI11
                                          abt_warnings abt_sanitize)
