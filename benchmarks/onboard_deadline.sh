#!/usr/bin/env bash
# The onboard loop's hard deadline, measured: `sar-mission onboard` (the loop
# the ROS node runs, against the simulated UAV) in offboard mode at both victim
# sites, planning against the wall clock, and a markdown table of each run's
# planner steps, late steps and the wall time from an observation to the
# setpoint that answered it (median and longest) against the deadline.
#
#   benchmarks/onboard_deadline.sh [--bin PATH] [--runs N] [--step-ms S] [--deadline-ms D]
#                                  [--out DIR]
#
# Defaults: build/release/examples/sar-mission/sar-mission, 5 seeds per site,
# 100 ms of planning a step against a 120 ms deadline. Build first with
#   cmake -S . -B build/release -DCMAKE_BUILD_TYPE=Release && cmake --build build/release
set -euo pipefail
cd "$(dirname "${BASH_SOURCE[0]}")/.."

bin=build/release/examples/sar-mission/sar-mission
runs=5
step_ms=100
deadline_ms=120
out=""
while [[ $# -gt 0 ]]; do
  case "$1" in
    --bin) bin=$2; shift 2 ;;
    --runs) runs=$2; shift 2 ;;
    --step-ms) step_ms=$2; shift 2 ;;
    --deadline-ms) deadline_ms=$2; shift 2 ;;
    --out) out=$2; shift 2 ;;
    *) echo "onboard_deadline.sh: unknown option $1" >&2; exit 2 ;;
  esac
done
[[ -x "$bin" ]] || { echo "onboard_deadline.sh: $bin not found; build it first" >&2; exit 1; }
[[ -n "$out" ]] || out=$(mktemp -d /tmp/abt-onboard-deadline.XXXXXX)
mkdir -p "$out"

config="$out/offboard-wall.yaml"
cat >"$config" <<YAML
mode: offboard
planner: {step_wall_ms: $step_ms, boot_wall_ms: 4000}
onboard: {step_deadline_ms: $deadline_ms, boot_deadline_ms: 4500}
YAML

echo "| site | seed | end | steps | late | median (ms) | longest (ms) | deadline (ms) |"
echo "|---|---|---|---|---|---|---|---|"
for site in L1 L2; do
  for seed in $(seq 1 "$runs"); do
    log="$out/$site-$seed.txt"
    "$bin" onboard --config "$config" --site "$site" --seed "$seed" --out "$out/$site-$seed" >"$log"
    end=$(sed -n 2p "$log" | sed 's/.*; //')
    read -r steps late median longest < <(sed -n 3p "$log" |
      sed -E 's/.*planner: ([0-9]+) steps, ([0-9]+) late; observation to setpoint median ([0-9.]+) ms, longest ([0-9.]+) ms.*/\1 \2 \3 \4/')
    echo "| $site | $seed | $end | $steps | $late | $median | $longest | $deadline_ms |"
  done
done
echo
echo "logs and pictures: $out"
