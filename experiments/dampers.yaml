# The paper's study on a car whose suspension is not linear: one-sided tyres
# (they never pull on the road), bump stops 50 mm from the design position,
# and dampers whose rebound/bump split is a design variable per axle. Beside
# it, the same car with symmetric dampers: what split to build, and what the
# split buys over the best symmetric design, on fresh realisations.
#   cargo run -- experiments/dampers.yaml
# The paper's budget for NSGA-II (150 × 200, 5 seeds per variant); the
# nonlinear kernel costs about 3.4 ms a design, so it runs in minutes.
extends: paper.yaml
name: dampers
description: >
  The paper's car with one-sided tyres and bump stops (50 mm, 250 kN/m), on
  the paper's road: front and rear springs, mean damping and rebound ratio
  (1 to 4) chosen by NSGA-II, against the same car with symmetric dampers.
vehicle: {speed: 15, bump_stops: {clearance: 0.05, stiffness: 250000}, tyres: {contact: one_sided}}
roads:
  - name: paper_road
    segments:
      - iso8608: {class: D, length: 180, seed: 1}
      - flat: {length: 15}
      - bump: {height: 0.08, length: 2.0}
      - flat: {length: 45}
  - name: d_random
    segments:
      - iso8608: {class: D, length: 240, seed: 4}
algorithms:
  - nsga2: {population: 150, generations: 200}
variants:
  split:                                 # the rebound ratio per axle a variable
    roads: [paper_road]
    bounds: {stiffness: [20000, 60000], damping: [1000, 5000], rebound_ratio: [1, 4]}
    validation: {on: [paper_road, d_random]}
  symmetric:                             # the same car, symmetric dampers
    roads: [paper_road]
    validation: {on: [paper_road, d_random]}
