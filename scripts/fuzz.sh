#!/usr/bin/env bash
# Fuzzes the .pomdp reader with libFuzzer, ASan and UBSan for a bounded time.
# Usage: bash scripts/fuzz.sh [extra libFuzzer flags...]
#
# Configures its own build folder with clang++ (the fuzz target and an
# instrumented copy of the reader, nothing else), seeds a fresh corpus from
# tests/data/pomdp/{pomdp,edge} and runs abt-pomdp-fuzz. Exits nonzero on any
# finding (a crash, a sanitizer report, a timeout, too much memory) and prints
# where the input that caused it was saved.
#
# Environment:
#   ABT_FUZZ_SECONDS  how long to fuzz (default 60)
#   ABT_FUZZ_DIR      build folder (default build/fuzz); the corpus and any
#                     findings go under it, never into the repository
#   ABT_JOBS          parallel build jobs (default: all cores)
# Reproduce a finding by running the target on the saved input:
#   build/fuzz/tests/fuzz/abt-pomdp-fuzz build/fuzz/findings/crash-...
set -euo pipefail
cd "$(dirname "${BASH_SOURCE[0]}")/.."

fuzz_dir=${ABT_FUZZ_DIR:-build/fuzz}
seconds=${ABT_FUZZ_SECONDS:-60}
jobs=${ABT_JOBS:-$(nproc 2>/dev/null || echo 2)}

bash scripts/install-deps.sh

# Only the reader is needed: the test suite, benchmarks, examples and the SAR
# plugin would add minutes of build for nothing the fuzzer runs.
cmake -S . -B "$fuzz_dir" \
  -DCMAKE_CXX_COMPILER=clang++ \
  -DCMAKE_BUILD_TYPE=RelWithDebInfo \
  -DABT_BUILD_FUZZERS=ON \
  -DABT_BUILD_TESTS=OFF \
  -DABT_BUILD_BENCHMARKS=OFF \
  -DABT_BUILD_EXAMPLES=OFF \
  -DABT_BUILD_SAR=OFF \
  -DABT_INSTALL=OFF
cmake --build "$fuzz_dir" --target abt-pomdp-fuzz --parallel "$jobs"

fuzzer="$fuzz_dir/tests/fuzz/abt-pomdp-fuzz"
corpus="$fuzz_dir/corpus"
findings="$fuzz_dir/findings"

# A fresh corpus each run, so a run's result depends on the seeds and the
# time alone; the fuzzer adds the inputs it finds interesting to it.
rm -rf "$corpus" "$findings"
mkdir -p "$corpus" "$findings"
cp tests/data/pomdp/pomdp/* tests/data/pomdp/edge/* "$corpus"/

# Long enough that no seed is cut (the largest, RockSample_4_4, is ~260 KB).
max_len=$(find "$corpus" -type f -printf '%s\n' | sort -n | tail -n 1)

# Stack traces for UBSan reports; libFuzzer sets what ASan needs.
export UBSAN_OPTIONS=${UBSAN_OPTIONS:-print_stacktrace=1:halt_on_error=1}

echo "fuzz: running $fuzzer for ${seconds}s (corpus $corpus, max_len $max_len)"
status=0
"$fuzzer" \
  -max_total_time="$seconds" \
  -timeout=10 \
  -rss_limit_mb=2048 \
  -max_len="$max_len" \
  -dict=tests/fuzz/pomdp.dict \
  -artifact_prefix="$findings/" \
  -print_final_stats=1 \
  "$@" \
  "$corpus" || status=$?

shopt -s nullglob
found=("$findings"/*)
if [[ $status -ne 0 || ${#found[@]} -gt 0 ]]; then
  echo "fuzz: FAILED (exit status $status)" >&2
  for input in "${found[@]}"; do
    echo "fuzz: finding saved in $input; reproduce with: $fuzzer $input" >&2
  done
  if [[ ${#found[@]} -eq 0 ]]; then
    echo "fuzz: no input was saved; see the fuzzer's output above" >&2
  fi
  exit 1
fi
echo "fuzz: no findings in ${seconds}s"
