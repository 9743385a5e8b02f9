# A test area of this project (not from the paper): a 40 x 90 m paddock
# whose long side runs 30 degrees west of north, so that neither the survey
# legs nor the planner's moves (heading 0) line up with its edges. Three trees
# and a parked car; two named sites, one in the open near the far corner and
# one beside a tree. Every key not given takes the default of
# paper_field_trial.yaml (the format's reference), so the planner, camera and
# reward are the paper's.
#
# Local coordinates are East-North-Up metres from the first corner; along the
# paddock (u across, v along) a point is (0.866 u - 0.5 v, 0.5 u + 0.866 v).

name: rotated paddock (40 x 90 m, three trees, a car)

survey:
  corners:
    - {lat: -27.3880000, lon: 152.8745000}  # (0, 0)
    - {lat: -27.3878195, lon: 152.8748502}  # (34.64, 20.00)
    - {lat: -27.3871161, lon: 152.8743953}  # (-10.36, 97.94)
    - {lat: -27.3872966, lon: 152.8740451}  # (-45.00, 77.94)
  altitude: 16
  speed: 2
  overlap: 0.3

home: {lat: -27.3881000, lon: 152.8746000, alt: 20}
start: {x: 0, y: 0, z: 16}

obstacles:
  resolution: 0.25
  cylinders:
    - {name: tree 1, centre: [-2.11, 27.65], radius: 2.5, base: 0, height: 5.0}   # u 12, v 25
    - {name: tree 2, centre: [-3.25, 61.63], radius: 2.5, base: 0, height: 6.0}   # u 28, v 55
    - {name: tree 3, centre: [-25.88, 72.82], radius: 3.0, base: 0, height: 7.0}  # u 14, v 76
  boxes:
    - {name: car, min: [19.0, 25.4, 0.0], max: [20.8, 29.9, 1.5]}                 # u 31, v 14

world:
  sites:
    - {name: open, position: [-12.56, 89.75]}   # u 34, v 84: in the open, near the far corner
    - {name: tree, position: [-6.94, 60.42]}    # 3.9 m from tree 2's centre, under its edge
  look_alikes:
    - {name: car, centre: [19.9, 27.65], radius: 2.4}
  victim: {length: 1.7, width: 0.5}
  match_radius: 3.0
  wind: {min_speed: 1.67, max_speed: 6.67, gust_fraction: 0.35, correlation_time: 2.0,
         push: 0.15, shake_deg: 0.6}
  gnss: {horizontal_sd: 0.6, vertical_sd: 0.4, correlation_time: 30}
