# The paper's study (Milojković et al., full-car passive suspension by NSGA-II),
# at its budget: population 150, 200 generations, front/rear pairs, the paper's
# bounds and limits, 15 s at 15 m/s, plus the ablations the paper leaves out.
name: paper
description: >
  The paper's study at its budget (population 150, 200 generations, front/rear
  pairs, 20–60 kN/m and 1–5 kNs/m, limits 0.15 m / 0.1 rad / 0.1 rad, 15 s at
  15 m/s), NSGA-II against a weighted-sum GA and NSGA-III at equal budget, on the paper's
  road (random broad-band excitation followed by a single bump), on an ISO 8608
  class C road and on a long-wave random road; grouping ablations; and the same
  optimisation on class D's expected values (a stationary road set), validated
  beside the sample-tuned designs on fresh realisations of the paper's road and
  of a bump-free class D road.
problem: full_car
vehicle: {speed: 15}                      # every other parameter: the paper's
simulation: {duration: 15.0, dt: 0.001}
roads:
  # Every random road set has a seed of its own (1, 2, 3, 4), so no two share
  # their phases at any realisation: realisation r of a segment draws from the
  # stream of (seed, r). Two sets given the same seed, class and band would be
  # the same road (a paired comparison, on purpose only).
  # The paper's words: "random broad-band excitation followed by a single road
  # bump, 15 s". Broad-band: ISO 8608 class D (a poor road; the class whose
  # baseline indices come nearest the paper's 1.83 m/s², 0.019 m, 0.034 rad
  # without breaking the roll limit), independent left and right tracks; then an
  # 8 cm, 2 m cosine bump under both tracks.
  - name: paper_road
    segments:
      - iso8608: {class: D, length: 180, seed: 1}
      - flat: {length: 15}
      - bump: {height: 0.08, length: 2.0}
      - flat: {length: 45}
  # Another ISO class, the whole 240 m random.
  - name: iso_c
    segments:
      - iso8608: {class: C, length: 240, seed: 2}
  # Random long waves only (0.011–0.15 cycles/m: 6.7 m and longer, at most
  # 2.25 Hz at 15 m/s), all near the body's resonance: the excitation under
  # which firmer damping helps comfort, as the paper found.
  - name: long_wave
    segments:
      - iso8608: {class: E, length: 240, seed: 3, band: [0.011, 0.15]}
  # paper_road's random part as a random process: class D's expected values
  # (independent tracks, the rear wheels' delay exact), no sample to tune to.
  # Peaks for the limits: 3 standard deviations.
  - name: d_expected
    stationary: {class: D}
  # The same class sampled, 240 m, no bump: a road set to validate on, where
  # the expectation is the whole truth (paper_road adds a bump it knows nothing
  # of). Seed 4, not paper_road's 1: with seed 1 its realisations would be
  # paper_road's random part, and paper_road's training sample would count as
  # out of sample here.
  - name: d_random
    segments:
      - iso8608: {class: D, length: 240, seed: 4}
grouping: front_rear
bounds: {stiffness: [20000, 60000], damping: [1000, 5000]}
objectives: [J1, J2, J3]
constraints: {max_suspension_travel: 0.15, max_roll: 0.1, max_pitch: 0.1}
algorithms:
  - nsga2: {population: 150, generations: 200}
  - weighted_sum_ga: {population: 150, generations: 200}
  - nsga3: {population: 150, generations: 200}   # 136 reference directions (15 partitions)
seeds: [1, 2, 3, 4, 5]
selection: balanced
designs:
  paper_optimized: {front_stiffness: 27800, rear_stiffness: 32150, front_damping: 3650, rear_damping: 4050}
# The published study: which design above is the paper's, and its Table 1.
paper:
  design: paper_optimized
  baseline: {J1: 1.83, J2: 0.019, J3: 0.034}
  optimized: {J1: 1.47, J2: 0.016, J3: 0.031}
  improvement: {J1: 19.7, J2: 15.8, J3: 8.82}
report: {road: paper_road}
# After the optimisation, every selected design, the baseline and the published
# design on 30 fresh realisations of each road set (each random segment
# drawing from the stream of (its seed, r)): what holds beyond the sample tuned to.
validation: {realisations: 30}
# Each variant overrides a few keys of the spec above; the first is the main one.
# Road sets and algorithms named in a variant are the ones defined above, with
# their budgets, so a spec that extends this one changes the budget in one place.
variants:
  front_rear:                           # the paper's study, its designs validated
    roads: [paper_road]                 # on its own road and on d_random
    validation: {on: [paper_road, d_random]}
    reference: {grid: 20}               # the front to measure the runs against: 20⁴ designs, refined
  other_roads:                          # the same on other road sets
    roads: [iso_c, long_wave]
    algorithms: [nsga2]
  uniform:                              # one spring and one damper for all wheels
    grouping: uniform
    roads: [paper_road]
    algorithms: [nsga2]
  per_wheel:                            # every wheel its own spring and damper
    grouping: per_wheel
    roads: [paper_road]
    algorithms: [nsga2]
  expectation:                          # tuned to class D's expected values, then
    roads: [d_expected]                 # validated on the same fresh realisations
    validation: {on: [paper_road, d_random]}  # as front_rear's designs
    reference: {grid: 20}
