# experiments/paper.yaml at a budget that runs in seconds, for tests and CI: the
# same roads, variants, designs and comparisons. Its expectations for `check`
# are in quick.expected.yaml.
extends: paper.yaml
name: quick
description: >
  The paper's study (experiments/paper.yaml) at a budget that runs in seconds:
  population 24, 10 generations, 2 seeds instead of 150 × 200 × 5. Its numbers
  guard the pipeline, not the paper's claims.
algorithms:
  - nsga2: {population: 24, generations: 10}
  - weighted_sum_ga: {population: 24, generations: 10}
  - nsga3: {population: 24, generations: 10}
seeds: [1, 2]
validation: {realisations: 3}
# The verdict's candidates drawn within a spring's ±5 % and a damper's ±10 %.
tolerances: {stiffness: 0.05, damping: 0.10, draws: 20}
# paper.yaml's variants, with the reference fronts on a coarse grid (6⁴
# designs, refined) so that CI runs the path in seconds. A spec that lists
# variants runs those, not its base's, so the list is repeated here whole.
variants:
  front_rear:
    roads: [paper_road]
    validation: {on: [paper_road, d_random]}
    reference: {grid: 6}
  other_roads:
    roads: [iso_c, long_wave]
    algorithms: [nsga2]
  uniform:
    grouping: uniform
    roads: [paper_road]
    algorithms: [nsga2]
  per_wheel:
    grouping: per_wheel
    roads: [paper_road]
    algorithms: [nsga2]
  expectation:
    roads: [d_expected]
    validation: {on: [paper_road, d_random]}
    reference: {grid: 6}
  duty_cycle:                           # one design for two loads × two speeds × two
    roads: [paper_road]                 # realisations: the scenario path, in seconds
    algorithms: [{nsga2: {population: 12, generations: 6}}]
    scenarios:
      realisations: 2
      loads:
        - {name: driver, weight: 0.6}
        - {name: loaded, weight: 0.4, vehicle: {sprung_mass: 1850, pitch_inertia: 2450, a: 1.7, b: 2.1}}
      speeds:
        - {speed: 12, weight: 0.5}
        - {speed: 15, weight: 0.5}
      statistic: mean
      constraints: all
