# The ROS integration test's onboard configuration (examples/ros): the
# built-in scenario (the paper's SERF trial) in hybrid mode, with a planner
# budget small enough that a two-core machine keeps up under AddressSanitizer
# while the simulation runs faster than real time.
mode: hybrid
detector: rgb
seed: 1
planner:
  boot_episodes: 2000
  step_episodes: 300
onboard:
  step_deadline_ms: 1000
