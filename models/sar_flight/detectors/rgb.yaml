# The RGB person detector of Sandino et al., "Reducing Object Detection
# Uncertainty from RGB and Thermal Data for UAV Outdoor Surveillance", IEEE
# Aerospace Conference 2022: an off-the-shelf MobileNet SSD (Caffe, PASCAL VOC
# weights, class "person" only) on an Intel Movidius Myriad X, fed frames
# downsized to 300 x 300 px (Sec. Vision Module). It runs here on the `rgb`
# camera preset (the Arducam B019701 of Tab. survey_params_rgb: 2.06 x
# 1.52 mm, f = 4.7 mm, 640 x 480 px, nadir; the Vision Module's text names a
# GoPro Hero 9, whose optics the paper does not give).
#
# This file is the built-in profile `rgb` and, with thermal.yaml, the
# reference for the format. Every key below is read; name, camera, detection
# and look_alike are required, the others default to the values of
# abt::sar::DetectorProfile; a key not listed here is an error. Heights are
# metres above ground, angles degrees.
#
# What the paper measured, and what these numbers are fitted to: the
# confidence of one planner step (Eq. det-conf: the share of the step's
# frames with a detection) rose from 19.51 % at 16 m, "because of the few
# number of pixels representing the mannequin ... and partial occlusion from
# the nearby tree" (victim at L2), to 90.0 % at 10 m "with a better viewpoint"
# (Fig. rgb_confidence). The tests (tests/sar_sim/detector_test.cpp) reproduce
# both from these numbers. Everything else is an assumption of this project,
# argued below from the paper's outcomes (Tab. metrics_rgb) where it can be.

name: rgb-mobilenet-ssd
camera: rgb

# Frames per second. 19.51 % is 8/41: the step held 41 frames, and a step is
# 4 s (Tab. initial_conds), so 41 / 4 = 10.25 Hz. 90.0 % is 36/40, a step of
# 40 frames: the same rate, give or take a frame at the step's ends.
frame_rate: 10.25

# P(victim detected in a frame | fully visible, no shake), by height, linear
# in between and constant beyond the ends. The detector needs pixels: at
# 16 m the footprint is 7.01 x 5.17 m and the mannequin (1.7 x 0.5 m, lying
# along the image's height) covers about 99 x 21 px of the 300 x 300 input,
# at the size of the SSD's smallest priors; at 10 m it covers 158 x 34 px.
#  - 10 m: 0.90, the paper's figure (the victim fully in view).
#  - 16 m: fitted so that at the paper's condition (L2, partly hidden, see
#    occlusion_exponent) a frame is positive with probability 8/41:
#    0.3585 * (2/3)^1.5 = 0.19514.
#  - below 10 m the gain levels off at the detector's ceiling (0.95 at 7 m:
#    VOC holds few people lying down seen from above, so even a well-resolved
#    mannequin is missed now and then); at z_min = 5.25 m the 1.70 m long
#    footprint is no longer than the body, which the image border cuts at
#    the slightest offset (0.93).
#  - above 16 m the body shrinks below the smallest priors: 0.02 at 24 m
#    (66 x 14 px), none at 30 m. The paper flew no higher than 16 m while
#    detecting.
detection:
  - [5.25, 0.93]
  - [7, 0.95]
  - [10, 0.90]
  - [16, 0.3585]
  - [24, 0.02]
  - [30, 0.0]

# Detection is multiplied by visibility^occlusion_exponent, the visibility
# being the share of the body with a clear line of sight to the camera
# (abt::sar::SimulatedWorld::victim_visibility, 15 points over the body).
# The paper's 16 m condition: the victim at L2, 3.2 m from the tree's centre
# (the default scenario's tree: 2.5 m radius, 5 m high, at (12, 44)), seen
# from 2 m east of it, over the tree's western side, where 10 of the 15
# points are in view (2/3). The exponent is above 1 because an SSD scores the
# person's whole outline: a body two-thirds visible is found about half as
# often (0.54) as one in the open, not two-thirds as often.
occlusion_exponent: 1.5

# ... and by exp(-(shake / shake_scale_deg)^2), with the shake of the frame
# in degrees. Most of the paper's false negatives came from vibration in
# strong wind (Fig. offboard_windy). 3 deg is 16 % of the camera's 18.4 deg
# vertical field of view, 78 of its 480 rows, nearly half the body's length
# at 16 m: a frame shaken that far keeps e^-1 = 37 % of its chance, one shaken
# by 1 deg 89 %. With the shipped scenario's wind (paper_field_trial.yaml:
# 0.6 deg of shake per m/s of gust, gusts of 0.35 of the mean wind per axis)
# a frame keeps on average 97 % of its chance in the trials' lightest wind
# (6 km/h) and 70 % in the strongest (24 km/h), where 35 positive frames of
# 41 at 10 m come in lulls only. The scale was chosen against the paper's
# planner-mode outcomes: with it, this project's mission simulator found the
# victim in 50 to 94 % of 16 seeded runs per mode and site (the paper: 57 to
# 80 %); with 2 deg, in 38 to 56 %.
shake_scale_deg: 3.0

# P(the car is reported as a person in a frame with its centre in view), by
# height. In mission mode (16 m, 2 m/s) one of five surveys at L1 recorded a
# false victim at the car (20 %), while the planner modes, which confirm
# only with 85 % of a step's frames positive, never confirmed it. A pass
# keeps the car's centre in view for 5.17 m / 2 m/s * 10.25 Hz = 26 frames,
# and legs 4.9 m apart put a point under one or two passes (1.43 on average):
# 1 - (1 - 0.006)^37 = 0.20 of the surveys hold a false detection at the car
# (0.15 with one pass, 0.27 with two), while the 35 positive frames of 41
# that confirming needs are out of reach. Closer, a better view resolves the car: 0.002 at 10 m, none at
# 6 m, where the car fills the frame.
look_alike:
  - [6, 0.0]
  - [10, 0.002]
  - [16, 0.006]

# P(a frame holds a detection at a random pixel). The paper traces every
# false positive to the car, so a survey (about 170 s, 1740 frames) must
# almost never hold one elsewhere: 2e-5 a frame gives one in 29 surveys.
spurious_rate: 2.0e-5

# The box centre's jitter (px, sd per axis): a few percent of a 158 x 46 px
# box (the body at 16 m in the 640 x 480 frame), 4.4 cm on the ground, far
# below the GNSS error.
pixel_noise: 4.0

# Scores (not reported in the paper): the usual output threshold of 0.5, true
# detections scoring higher than false ones on average; only their order
# matters, as the planner reads the highest-scoring victim of a frame.
true_score_mean: 0.70
false_score_mean: 0.55
score_sd: 0.10
score_threshold: 0.5

# The share of a planner step's frames that confirms a victim under the
# `revised` planner preset (the `paper` preset keeps the paper's zeta, 0.85).
# The rule, the same for every shipped profile: what the detector gives over
# a victim in full view at its best height in the trials' strongest wind,
# rounded down to a tenth. Here 0.95 (at 7 m) times the 70 % of its chance a
# frame keeps in 24 km/h (shake_scale_deg above) is 0.665: 0.6. The paper's
# 0.85 needs a frame to keep 89 % of its chance, which only winds below
# about 12 km/h allow, so in the stronger half of the trials' range an
# inspection could never confirm. The worst false source stays far below
# 0.6: the car, at 0.6 % of frames, fills 25 of a step's 41 frames with
# probability under 1e-40.
confirmation_threshold: 0.6

# The chance the planner gives a step with the victim under the camera of
# reporting no detection (the `revised` preset; the paper's model, and a
# profile without the key, take 0: one step without a detection rules out
# all the camera saw). The rule, the same for every shipped profile: the
# share of such steps the simulator measures, rounded up to a tenth, so that
# the planner never trusts a silent step more than the detector deserves.
# Measured on 2026-12-23 over 30 runs each of offboard and hybrid mode at
# L1, L2 and random sites (the planner steps whose reported pose had the
# victim inside the footprint): 44 of 811, 5.4 %.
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
# --mode hybrid,offboard --site random --runs 200 --seed 21` (its table of
# the confidence over the victim by height), before this key existed:
#   16 m 0.308 (519 steps), 14 m 0.417 (461), 12 m 0.563 (463), 10 m 0.645 (174).
# Eq. zeta gives 0.10, 0.27, 0.43 and 0.60 there.
planner_confidence:
  - [10, 0.65]
  - [12, 0.56]
  - [14, 0.42]
  - [16, 0.31]
