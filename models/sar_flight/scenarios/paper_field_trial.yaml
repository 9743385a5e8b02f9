# The field trial of Sandino et al., "Reducing Object Detection Uncertainty
# from RGB and Thermal Data for UAV Outdoor Surveillance", IEEE Aerospace
# Conference 2022: a grazing paddock at the Samford Ecological Research
# Facility (SERF), Queensland, with a 5 m tree and a parked car.
#
# This file is the built-in default scenario and the reference for the format.
# Every key is optional except survey (corners or plan); a key not listed here,
# or one given twice in a mapping, is an error. Lengths are metres, angles
# degrees, times seconds. Local coordinates are East-North-Up metres from the
# first survey corner.
#
# Sources: Tab. survey_params_rgb (corners, camera, survey), Tab. initial_conds
# (planner), Tab. reward_vars (reward). The obstacles' positions and sizes are
# not given in the paper (only a photograph, Fig. serf); the values below are
# assumptions of this project, placed to match the paper's description: the
# tree near the upper centre of the area, the car in the open.

name: SERF field trial (Sandino et al. 2022)

survey:
  # WGS84 polygon, in order; the first corner (bottom left) anchors the local
  # frame. It must be a simple polygon: no crossing edges, no corner twice
  # (it closes by itself: do not repeat the first corner at the end), not all
  # on one line. Instead of corners, `plan: file.plan` reads the survey
  # polygon of a QGroundControl plan (a path relative to this file).
  corners:
    - {lat: -27.3892765, lon: 152.8727722}  # bottom left
    - {lat: -27.3892746, lon: 152.8730164}  # bottom right
    - {lat: -27.3887138, lon: 152.8730164}  # top right
    - {lat: -27.3887138, lon: 152.8727722}  # top left
  # The lawnmower of mission mode.
  altitude: 16
  speed: 2
  overlap: 0.3

# Take-off position p_u0 (WGS84, altitude above ground).
home: {lat: -27.3897972, lon: 152.8732300, alt: 20}

# Where the planner takes over (local): the bottom-left corner at z_max.
start: {x: 0, y: 0, z: 16}

# A preset (rgb, thermal) or a full description:
#   camera: {name: my-cam, sensor_width_mm: 6.17, sensor_height_mm: 4.55,
#            focal_length_mm: 4.5, width_px: 4000, height_px: 3000,
#            pitch_deg: 0, roll_deg: 0, yaw_deg: 0}
# A preset may be adjusted: {preset: rgb, pitch_deg: 10}.
camera: rgb

planner:
  z_min: 5.25            # minimum altitude
  z_max: 16              # maximum altitude
  climb_step: 2          # delta_z
  overlap: 0.4           # lambda: frame overlap of a horizontal step
  threshold: 0.85        # zeta: confidence that confirms a victim
  zeta_min: 0.10         # minimum detection confidence
  confidence_reading: decreasing   # or literal: Eq. zeta as printed
  discount: 0.95         # gamma
  time_step: 4           # Delta t
  max_time: 600          # t_max
  heading_deg: 0         # compass heading of the UAV (constant)
  uav_radius: 0.35       # collision radius (Holybro X500: 0.41 m frame)
  clearance: 0           # the planner's margin beyond it, m (the revised preset: at least 1)
  position_noise: 0.1    # sd of an executed move, per axis
  victim_position_noise: 0.5   # sd of the victim position estimate
  confidence_noise: 0.1  # sd of the confidence, for particle weighting
  position_bucket: 2.0   # observation key cells: UAV position
  victim_bucket: 2.0     #   victim position estimate
  confidence_bucket: 0.1 #   confidence
  footprint_cell: 0.5    # footprint map resolution

reward:                  # Tab. reward_vars
  crash: -50
  out_of_region: -25
  detection: 25
  confirmation: 50
  action: -2.5
  overlap: -5

obstacles:
  resolution: 0.25       # OctoMap voxel edge
  # `octomap: file.bt` (or .ot) loads a map instead of the shapes below. A
  # shape may reach past the survey area, but one wholly farther from the
  # area's bounding box than the camera sees past its edge at planner.z_max
  # (4.4 m here) is refused as a coordinate mistake.
  cylinders:
    - {name: tree, centre: [12.0, 44.0], radius: 2.5, base: 0, height: 5.0}
  boxes:
    - {name: car, min: [15.0, 17.0, 0.0], max: [16.8, 21.5, 1.5]}

victim_prior:
  kind: area             # area: the whole survey (offboard); footprint: one footprint (hybrid)
  # footprint_at: [x, y, z]   the UAV position whose footprint bounds the victim (kind footprint)
  absent_probability: 0  # prior probability that there is no victim

# The simulated world of the mission simulator (sar-mission): the truth that
# the planner does not see. Not used by the planner model itself.
world:
  # Where the victim (the paper's mannequin) lies. The paper shows the two
  # locations only in photographs (Fig. victim_locations); these positions
  # are this project's assumptions, placed as the text describes them: L1
  # in the open, nearer the survey's limits; L2 beside the tree, near the
  # upper centre, partly hidden by the canopy from some viewpoints. A site
  # must lie inside the survey area and not inside an obstacle.
  sites:
    - {name: L1, position: [20.0, 8.0]}
    - {name: L2, position: [9.0, 45.0]}
  # Objects the detector takes for a person: the car caused the paper's
  # false positives. A disc about the car box above; like an obstacle, it
  # must lie within the camera's reach of the survey area.
  look_alikes:
    - {name: car, centre: [15.9, 19.25], radius: 2.4}
  victim: {length: 1.7, width: 0.5}   # an adult lying down, along y
  match_radius: 3.0      # a report this close to the truth is a true positive (m)
  # Mean wind drawn per run from the trial's 6 to 24 km/h; gusts push the
  # UAV and shake the camera (docs/SAR.md explains the numbers).
  wind: {min_speed: 1.67, max_speed: 6.67, gust_fraction: 0.35, correlation_time: 2.0,
         push: 0.15, shake_deg: 0.6}
  # Error of the reported position: an uncorrected single-band GNSS.
  gnss: {horizontal_sd: 0.6, vertical_sd: 0.4, correlation_time: 30}
