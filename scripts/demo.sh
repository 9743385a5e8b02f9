#!/usr/bin/env bash
# Builds abt in Release and runs the main demonstration.
# Usage: bash scripts/demo.sh [abt-bench arguments...]
#   With no arguments it runs the default job below.
set -euo pipefail
cd "$(dirname "${BASH_SOURCE[0]}")/.."

build_dir=build/release
jobs=$(nproc 2>/dev/null || echo 2)
default_job=(--problem tag --runs 5 --time-ms 100)

bash scripts/install-deps.sh

cmake -S . -B "$build_dir" -DCMAKE_BUILD_TYPE=Release -DABT_BUILD_TESTS=OFF
cmake --build "$build_dir" --parallel "$jobs"

bench="$build_dir/benchmarks/abt-bench"
if [[ ! -x "$bench" ]]; then
  echo "demo: $bench was not built (is benchmarks/ in the tree and ABT_BUILD_BENCHMARKS on?)" >&2
  exit 1
fi

if [[ $# -gt 0 ]]; then
  exec "$bench" "$@"
fi
exec "$bench" "${default_job[@]}"
