# A test area of this project (not from the paper): an L-shaped field, a
# 60 x 25 m strip along the south edge and a 25 x 45 m arm north of its west
# end, so that the survey polygon is not convex (the middle of its bounding
# box lies outside it). Two trees and a parked car; two named sites, one in
# the open at the end of the strip and one beside the taller tree. Every key
# not given takes the default of paper_field_trial.yaml (the format's
# reference), so the planner, camera and reward are the paper's.
#
# Local coordinates are East-North-Up metres from the first corner.

name: L-shaped field (non-convex, two trees, a car)

survey:
  corners:
    - {lat: -27.3905000, lon: 152.8700000}  # (0, 0)
    - {lat: -27.3905000, lon: 152.8706066}  # (60, 0)
    - {lat: -27.3902744, lon: 152.8706066}  # (60, 25)
    - {lat: -27.3902744, lon: 152.8702528}  # (25, 25): the inner corner
    - {lat: -27.3898683, lon: 152.8702528}  # (25, 70)
    - {lat: -27.3898683, lon: 152.8700000}  # (0, 70)
  altitude: 16
  speed: 2
  overlap: 0.3

home: {lat: -27.3906000, lon: 152.8699000, alt: 20}
start: {x: 0, y: 0, z: 16}

obstacles:
  resolution: 0.25
  cylinders:
    - {name: tree 1, centre: [45.0, 12.0], radius: 2.5, base: 0, height: 6.0}
    - {name: tree 2, centre: [12.0, 50.0], radius: 3.0, base: 0, height: 7.0}
  boxes:
    - {name: car, min: [6.0, 18.0, 0.0], max: [7.8, 22.5, 1.5]}

world:
  sites:
    - {name: open, position: [54.0, 19.0]}   # near the east end of the strip
    - {name: tree, position: [15.6, 50.8]}   # 3.7 m from tree 2's centre, under its edge
  look_alikes:
    - {name: car, centre: [6.9, 20.25], radius: 2.4}
  victim: {length: 1.7, width: 0.5}
  match_radius: 3.0
  wind: {min_speed: 1.67, max_speed: 6.67, gust_fraction: 0.35, correlation_time: 2.0,
         push: 0.15, shake_deg: 0.6}
  gnss: {horizontal_sd: 0.6, vertical_sd: 0.4, correlation_time: 30}
