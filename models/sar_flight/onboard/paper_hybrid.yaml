# An onboard configuration with the paper's timing (Sandino et al. 2022,
# Sec. POMDP solver): 4 s of planning before the first inspection step, then
# about 0.6 s of a 4 s step for the planner (the UAV had 3.4 s to reach each
# setpoint). Planning is against the wall clock, so runs are not reproducible;
# the deadlines bound the planner's answer (docs/INTEGRATION.md, "Faults").
#   abt-sar-node _config:=paper_hybrid.yaml
#   sar-mission onboard --config paper_hybrid.yaml   (a dry run)
mode: hybrid
detector: rgb
preset: paper          # the paper's zeta (0.85) and reward, not this project's revision
planner:
  boot_wall_ms: 4000
  step_wall_ms: 500
onboard:
  boot_deadline_ms: 4500
  step_deadline_ms: 600
