# A small hatchback, not the paper's car: its own mass, inertias, geometry,
# speed, road, baseline, bounds, limits and a named design `sport`, and no
# `paper:` block, so its report says nothing of the paper. Runs in seconds:
#   cargo run -- experiments/examples/small_car.yaml
# Its report is committed in reports/small_car/ and checked by CI.
name: small_car
description: >
  A 1 200 kg hatchback at 20 m/s on an ISO class C road with a pothole:
  front/rear springs and dampers for comfort, road holding and attitude.
vehicle:
  sprung_mass: 1200
  unsprung_mass: 35
  roll_inertia: 400
  pitch_inertia: 1600
  a: 1.1
  b: 1.5
  c: 0.75
  d: 0.75
  tire_stiffness: 180000
  speed: 20
  anti_roll_bar: {front: 15000, rear: 6000}   # N/m, across each axle
  seats:                                      # where the report judges comfort
    - {name: driver, x: 0.2, y: 0.35}
    - {name: rear_right, x: -0.7, y: -0.35}
simulation: {duration: 10.0, dt: 0.001}
roads:
  - name: class_c
    segments:
      - iso8608: {class: C, length: 200, seed: 7}
      - bump: {kind: pothole, height: 0.05, length: 1.0}
      - flat: {length: 40}
grouping: front_rear
bounds: {stiffness: [15000, 45000], damping: [800, 4000]}
baseline: {front_stiffness: 25000, rear_stiffness: 22000, front_damping: 1800, rear_damping: 1600}
designs:
  sport: {front_stiffness: 32000, rear_stiffness: 30000, front_damping: 2600, rear_damping: 2400}
objectives: [J1, J2, J3]
constraints: {max_suspension_travel: 0.12, max_roll: 0.08, max_pitch: 0.08}
algorithms:
  - nsga2: {population: 60, generations: 40}
seeds: [1, 2, 3]
selection: balanced
validation: {realisations: 10}
# Ride guides the report checks each design against (per axle; not limits).
targets: {ride_frequency: [1.0, 1.6], damping_ratio: [0.2, 0.45], frequency_ratio: [1.0, 1.25]}
