#!/usr/bin/env bash
# Configures, builds and runs abt's whole test suite (slow tests included).
# Usage: bash scripts/test.sh [ctest arguments...]
#   bash scripts/test.sh                 everything
#   bash scripts/test.sh -L core         one part (labels: core, classic,
#                                        pomdp_file, sar, flight, simulator,
#                                        onboard, ros, package, architecture,
#                                        examples, bench, support, slow)
#   bash scripts/test.sh -LE slow        all but the slow tests
#   bash scripts/test.sh -R Guard        tests whose name matches
#
# Environment:
#   ABT_BUILD_DIR   build folder (default build/test)
#   ABT_BUILD_TYPE  CMAKE_BUILD_TYPE (default RelWithDebInfo)
#   ABT_JOBS        parallel build and test jobs (default: all cores)
#   ABT_CMAKE_ARGS  more cmake options, split on spaces
#   ABT_SKIP_DEPS=1 do not check the system packages (scripts/install-deps.sh),
#                   for a machine already set up or one without apt
# Example, a sanitizer build beside the normal one:
#   ABT_BUILD_DIR=build/asan ABT_CMAKE_ARGS=-DABT_SANITIZE=ON bash scripts/test.sh
set -euo pipefail
cd "$(dirname "${BASH_SOURCE[0]}")/.."

build_dir=${ABT_BUILD_DIR:-build/test}
build_type=${ABT_BUILD_TYPE:-RelWithDebInfo}
jobs=${ABT_JOBS:-$(nproc 2>/dev/null || echo 2)}
read -r -a cmake_args <<<"${ABT_CMAKE_ARGS:-}"

bash scripts/install-deps.sh

cmake -S . -B "$build_dir" \
  -DCMAKE_BUILD_TYPE="$build_type" \
  -DABT_BUILD_TESTS=ON \
  -DABT_WARNINGS_AS_ERRORS=ON \
  "${cmake_args[@]}"
cmake --build "$build_dir" --parallel "$jobs"
ctest --test-dir "$build_dir" --output-on-failure --parallel "$jobs" "$@"

# What the ROS integration test measured (the setpoint rate, the planner's
# step times, the victim), for the log: CTest shows a passing test's output
# only in its own log file.
log="$build_dir/Testing/Temporary/LastTest.log"
if [[ -f "$log" ]] && grep -q '^abt-sim-uav: end' "$log"; then
  echo "== ros_integration measured:"
  awk '/Testing: ros_integration$/ { on = 1 } on && /<end of output>/ { exit } on' "$log" |
    grep -E '^abt-sim-uav: |^  (setpoints|planner|victim|UAV): '
fi
