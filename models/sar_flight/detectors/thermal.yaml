# The thermal person detector of Sandino et al., "Reducing Object Detection
# Uncertainty from RGB and Thermal Data for UAV Outdoor Surveillance", IEEE
# Aerospace Conference 2022: a TinyYoloV2 trained with Microsoft Azure Custom
# Vision on 5175 thermal images of adults (lying, standing, waving; 5 to 40 m
# above them, nadir and 45 deg views), on a FLIR Tau 2 streaming through a
# ThermalCapture unit (the scalability test of Sec. Results and Discussion).
# It runs here on the `thermal` camera preset (Tau 2 640 with the 19 mm lens:
# 10.88 x 8.70 mm, 640 x 512 px, nadir; data-sheet values, the paper lists
# none). The format is that of rgb.yaml, which documents it.
#
# What the paper measured: in a hybrid-mode preview flight at dawn (7 to
# 14 deg C) the confidence of a planner step rose from 31.75 % to 83.33 % as
# the UAV went down to inspect (Fig. thermal_confidence). The figure's
# heights are not printed; we read them as the RGB trial's 16 m and 10 m,
# the survey altitude and the height the RGB inspection reached. Nor does the
# paper say where the mannequin lay in that flight (no tree is mentioned), so
# the figures are taken with the victim in the open. The tests
# (tests/sar_sim/detector_test.cpp) reproduce both; the rest is argued below.

name: thermal-tinyyolov2
camera: thermal

# 31.75 % is 20/63: 63 frames in a 4 s step, 15.75 Hz. 83.33 % is 50/60 (or
# 55/66), a step of 60 to 66 frames: 15 to 16.5 Hz, the same rate within
# a frame or two.
frame_rate: 15.75

# P(victim detected in a frame | fully visible, no shake), by height. At
# 16 m the footprint is 9.16 x 7.33 m and the body covers about 96 x 23 px of
# TinyYoloV2's 416 x 416 input, much as the RGB detector sees it; at 10 m,
# 154 x 36 px.
#  - 16 m: 0.3175 and 10 m: 0.8333, the paper's figures.
#  - below 10 m the gain levels off at 0.90, lower than the RGB ceiling:
#    TinyYoloV2 is the smaller, less accurate network (an assumption: the
#    paper gives no accuracy for its thermal model). The 2.41 m long footprint
#    at z_min still holds the whole body.
#  - above 16 m recall falls more slowly than the RGB detector's, as the
#    training images reach 40 m: 0.10 at 24 m, none at 40 m (38 x 9 px).
detection:
  - [5.25, 0.90]
  - [10, 0.8333]
  - [16, 0.3175]
  - [24, 0.10]
  - [40, 0.0]

# A partly hidden body is still a warm blob against a paddock at 7 to 14 deg C;
# detection is taken in proportion to the visible share (exponent 1), where
# the RGB detector, which scores an outline, loses more.
occlusion_exponent: 1.0

# A microbolometer does not expose a frame: each pixel follows the scene with
# a thermal time constant of the order of 10 ms, several times a daylight CMOS
# exposure, so vibration smears a thermal frame more for the same shake,
# although 2.25 deg is only 8.7 % of the Tau 2's 25.8 deg vertical field of
# view (45 of 512 rows). We take three quarters of the RGB scale; an
# assumption, as the paper reports no thermal false negatives. With the
# shipped scenario's wind a frame keeps on average 95 % of its chance in
# 6 km/h of wind and 56 % in 24 km/h.
shake_scale_deg: 2.25

# The car is not warm: parked before dawn it sits at the ambient temperature
# and its glass mirrors the cold sky, so it seldom passes for a person.
# 0.0005 a frame at 16 m: a pass keeps its centre in view for
# 7.33 m / 2 m/s * 15.75 Hz = 58 frames, 83 on average over the one or two
# passes of a survey at the RGB trial's 30 % overlap, so 4 % of the surveys
# hold a false detection at the car (against the RGB detector's 20 %).
look_alike:
  - [6, 0.0]
  - [10, 0.0002]
  - [16, 0.0005]

# A survey of about 170 s is 2680 frames; 1e-5 a frame puts a detection at a
# random place in one survey of 37. Warm patches of ground are few at dawn.
spurious_rate: 1.0e-5

# The box centre's jitter (px, sd per axis): a few percent of a 119 x 35 px
# box (the body at 16 m in the 640 x 512 frame), 4.3 cm on the ground.
pixel_noise: 3.0

# Scores, as for the RGB detector: not reported; only their order matters.
true_score_mean: 0.70
false_score_mean: 0.55
score_sd: 0.10
score_threshold: 0.5

# The share of a planner step's frames that confirms a victim under the
# `revised` planner preset (the `paper` preset keeps the paper's zeta, 0.85,
# which the paper's own thermal detector never reached: it peaked at
# 83.33 %). The rule of rgb.yaml: what the detector gives over a victim in
# full view at its best height in the trials' strongest wind, rounded down
# to a tenth: 0.90 (at 5.25 m) times the 56 % of its chance a frame keeps in
# 24 km/h is 0.504: 0.5. The cold car, at 0.05 % of frames, fills 32 of a
# step's 63 frames with probability under 1e-80.
confirmation_threshold: 0.5

# The chance the planner gives a step with the victim under the camera of
# reporting no detection (the `revised` preset; the paper's model, and a
# profile without the key, take 0: one step without a detection rules out
# all the camera saw). The rule, the same for every shipped profile: the
# share of such steps the simulator measures, rounded up to a tenth, so that
# the planner never trusts a silent step more than the detector deserves.
# Measured on 2026-12-23 over 30 runs each of offboard and hybrid mode at
# L1, L2 and random sites (the planner steps whose reported pose had the
# victim inside the footprint): 46 of 794, 5.8 %.
miss_probability: 0.1

# The share of a planner step's frames (of those with the victim in view)
# that the planner's model predicts over a victim, by height (the `revised`
# preset; the paper's model, and a profile without the key, take Eq. zeta,
# a line in the UAV-victim distance from zeta_min at 16 m). The rule, the
# same for every shipped profile: the mean measured confidence of the
# planner steps over the victim that reported a detection, at the heights
# every inspection passes (16 m down in 2 m steps to 10 m), rounded to two
# decimals; the curve holds its 10 m value below, where the few steps come
# from inspections that could not confirm higher (in stronger wind, or
# beside a canopy). Measured on 2026-12-24 with `sar-mission evaluate
# --detector thermal --mode hybrid,offboard --site random --runs 200 --seed
# 21` (its table of
# the confidence over the victim by height), before this key existed:
#   16 m 0.248 (548 steps), 14 m 0.342 (448), 12 m 0.464 (491), 10 m 0.511 (178).
# Eq. zeta gives 0.10, 0.27, 0.43 and 0.60 there.
planner_confidence:
  - [10, 0.51]
  - [12, 0.46]
  - [14, 0.34]
  - [16, 0.25]
