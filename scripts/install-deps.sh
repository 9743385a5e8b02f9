#!/usr/bin/env bash
# Installs the Debian packages abt needs to build, test and run its demo.
# Usage: bash scripts/install-deps.sh
#   As root it installs what is missing; otherwise it prints the command to run
#   and fails. ABT_SKIP_DEPS=1 skips the check (for machines set up by hand).
set -euo pipefail
cd "$(dirname "${BASH_SOURCE[0]}")/.."

# The one list of the project's system packages. Add new ones here.
packages=(
  g++
  cmake
  make
  libgtest-dev
  libgmock-dev
  libbenchmark-dev
  libcli11-dev
  nlohmann-json3-dev
  # abt::pomdp_file (models/pomdp_file): gzipped files, POMDPX
  zlib1g-dev
  libpugixml-dev
  # the .pomdp reader's fuzz target (scripts/fuzz.sh): clang with libFuzzer
  clang
  libclang-rt-dev
  # abt::sar (models/sar) and its tests
  libeigen3-dev
  liboctomap-dev
  libgeographiclib-dev
  libyaml-cpp-dev
  libboost-dev
  # the ROS 1 binding (examples/ros) and its integration test: roscpp and the
  # messages, found through pkg-config; roscore, rosparam and rostopic
  pkgconf
  libroscpp-dev
  libstd-msgs-dev
  libgeometry-msgs-dev
  libros-rosgraph-msgs-dev
  python3-roslaunch
  python3-rosparam
  python3-rostopic
)

if [[ "${ABT_SKIP_DEPS:-0}" == 1 ]]; then
  echo "install-deps: ABT_SKIP_DEPS=1, not checking packages"
  exit 0
fi

if ! command -v dpkg-query >/dev/null 2>&1; then
  echo "install-deps: dpkg-query not found; this script knows Debian and Ubuntu only." >&2
  echo "install-deps: install the equivalents of: ${packages[*]}" >&2
  echo "install-deps: then rerun with ABT_SKIP_DEPS=1" >&2
  exit 1
fi

missing=()
for package in "${packages[@]}"; do
  status=$(dpkg-query -W -f='${db:Status-Status}' "$package" 2>/dev/null || true)
  if [[ "$status" != installed ]]; then
    missing+=("$package")
  fi
done

if [[ ${#missing[@]} -eq 0 ]]; then
  echo "install-deps: all ${#packages[@]} packages are installed"
  exit 0
fi

echo "install-deps: missing: ${missing[*]}"
if [[ "$(id -u)" -ne 0 ]]; then
  echo "install-deps: not root; install them with:" >&2
  echo "  sudo apt-get install -y --no-install-recommends ${missing[*]}" >&2
  exit 1
fi

export DEBIAN_FRONTEND=noninteractive
apt-get update
apt-get install -y --no-install-recommends "${missing[@]}"
