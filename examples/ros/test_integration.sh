#!/usr/bin/env bash
# The ROS 1 binding's integration test (CTest: ros_integration).
# Usage: test_integration.sh <abt-sar-node> <abt-sim-uav> <onboard.yaml> [_param:=value ...]
#   The extra arguments go to abt-sim-uav (e.g. _site:=L2 to see the test fail).
#
# It starts a roscore of its own on a free port (logs in a temporary folder,
# nothing in $HOME), sets /use_sim_time, runs abt-sim-uav (the simulated UAV
# and detector, which owns /clock and judges the run) and abt-sar-node (the
# onboard planner) on the same configuration, and exits with abt-sim-uav's
# status (which judges the run), or 1 if abt-sar-node failed (a sanitizer
# report, an exception). Exit status 77 (a skip for CTest) when roscore is
# not installed.
#
# Environment: ABT_ROS_TEST_TIMEOUT (s of wall time, default 200),
# ABT_ROS_TEST_SPEEDUP (the simulation's speed-up, default 3).
set -u

if [[ $# -lt 3 ]]; then
  echo "usage: $0 <abt-sar-node> <abt-sim-uav> <onboard.yaml> [_param:=value ...]" >&2
  exit 2
fi
node=$1
sim=$2
config=$3
shift 3

if ! command -v roscore >/dev/null 2>&1; then
  echo "SKIP: roscore not found (install the ROS packages with scripts/install-deps.sh)"
  exit 77
fi
for tool in rosparam rostopic python3; do
  if ! command -v "$tool" >/dev/null 2>&1; then
    echo "SKIP: $tool not found (install the ROS packages with scripts/install-deps.sh)"
    exit 77
  fi
done

timeout_s=${ABT_ROS_TEST_TIMEOUT:-200}
speedup=${ABT_ROS_TEST_SPEEDUP:-3}

work=$(mktemp -d "${TMPDIR:-/tmp}/abt-ros-test.XXXXXX")
export ROS_HOME="$work/ros-home"
export ROS_LOG_DIR="$work/log"
export ROS_IP=127.0.0.1
unset ROS_HOSTNAME
mkdir -p "$ROS_HOME" "$ROS_LOG_DIR"

# A free TCP port for the master (the kernel picks one; it is released again
# at once, so another program could take it in between: unlikely on a CI box).
port=$(python3 -c 'import socket; s = socket.socket(); s.bind(("127.0.0.1", 0)); print(s.getsockname()[1])')
export ROS_MASTER_URI="http://127.0.0.1:$port"

core_pid=""
sim_pid=""
node_pid=""

stop_pid() {  # stop_pid <pid> <seconds to wait after SIGINT>
  local pid=$1 wait_s=$2
  [[ -n "$pid" ]] || return 0
  kill -0 "$pid" 2>/dev/null || return 0
  kill -INT "$pid" 2>/dev/null
  for ((i = 0; i < wait_s * 10; ++i)); do
    kill -0 "$pid" 2>/dev/null || return 0
    sleep 0.1
  done
  kill -KILL "$pid" 2>/dev/null
}

cleanup() {
  stop_pid "$node_pid" 5
  stop_pid "$sim_pid" 5
  stop_pid "$core_pid" 10
  wait 2>/dev/null
  rm -rf "$work"
}
trap cleanup EXIT
trap 'exit 130' INT TERM

echo "== ros_integration: roscore on port $port (logs in $work)"
roscore -p "$port" >"$work/roscore.log" 2>&1 &
core_pid=$!
up=0
for ((i = 0; i < 300; ++i)); do
  if rostopic list >/dev/null 2>&1; then
    up=1
    break
  fi
  if ! kill -0 "$core_pid" 2>/dev/null; then break; fi
  sleep 0.1
done
if [[ $up != 1 ]]; then
  echo "FAIL: roscore did not answer within 30 s"
  cat "$work/roscore.log"
  exit 1
fi
rosparam set /use_sim_time true

# World seed 26 is a calm day (mean wind 7 km/h): the planner confirms the
# victim at L1 in every one of 200 runs of the in-process loop with this
# configuration (planner seeds 1 to 200), within 200 s of simulated time.
# Windier seeds fail now and then, as in the paper (hybrid mode: 80 % true
# positives), which is the planner's statistics, not the binding's.
start=$(date +%s)
"$sim" _config:="$config" _speedup:="$speedup" _seed:=26 "$@" >"$work/sim.log" 2>&1 &
sim_pid=$!
"$node" _config:="$config" >"$work/node.log" 2>&1 &
node_pid=$!

# abt-sim-uav ends the test; it waits for abt-sar-node on its own.
sim_status=""
for ((i = 0; i < timeout_s * 10; ++i)); do
  if ! kill -0 "$sim_pid" 2>/dev/null; then
    wait "$sim_pid"
    sim_status=$?
    break
  fi
  sleep 0.1
done
if [[ -z "$sim_status" ]]; then
  echo "FAIL: abt-sim-uav did not finish within $timeout_s s"
  stop_pid "$sim_pid" 5
  sim_status=1
fi
sim_pid=""

# The planner node ends its run when it confirms a victim; give it a moment,
# then stop it (it prints its summary either way).
for ((i = 0; i < 100; ++i)); do
  kill -0 "$node_pid" 2>/dev/null || break
  sleep 0.1
done
stop_pid "$node_pid" 10
wait "$node_pid" 2>/dev/null
node_status=$?
node_pid=""
elapsed=$(($(date +%s) - start))

echo "== abt-sar-node (exit status $node_status)"
cat "$work/node.log"
echo "== abt-sim-uav (exit status $sim_status)"
cat "$work/sim.log"
status=$sim_status
if [[ $status == 0 && $node_status != 0 ]]; then
  echo "FAIL: abt-sar-node exited with status $node_status"
  status=1
fi
echo "== ros_integration: $elapsed s of wall time, exit status $status"
exit "$status"
