#!/usr/bin/env bash
# Builds abt in Release and runs the main job: one simulated search mission on
# the built-in default scenario (the paper's field trial at SERF), in hybrid
# mode with the victim beside the tree (L2), written to sar-mission-out/.
# Usage: bash scripts/demo.sh [sar-mission arguments...]
#   With no arguments it runs the default job below; with arguments it runs
#   sar-mission with them, e.g.  bash scripts/demo.sh evaluate --runs 20
set -euo pipefail
cd "$(dirname "${BASH_SOURCE[0]}")/.."

build_dir=build/release
jobs=$(nproc 2>/dev/null || echo 2)
default_job=(run --mode hybrid --site L2 --out sar-mission-out)

bash scripts/install-deps.sh

cmake -S . -B "$build_dir" -DCMAKE_BUILD_TYPE=Release -DABT_BUILD_TESTS=OFF
cmake --build "$build_dir" --parallel "$jobs"

program="$build_dir/examples/sar-mission/sar-mission"
if [[ ! -x "$program" ]]; then
  echo "demo: $program was not built (are ABT_BUILD_SAR and ABT_BUILD_EXAMPLES on?)" >&2
  exit 1
fi

if [[ $# -gt 0 ]]; then
  exec "$program" "$@"
fi
"$program" "${default_job[@]}"
echo
echo "demo: the pictures (SVG), the victim's coordinates (GeoJSON, CSV) and the run's log"
echo "demo: are in sar-mission-out/; the paper's tables come from"
echo "demo:   bash scripts/demo.sh evaluate --runs 100 --out sar-mission-eval"
