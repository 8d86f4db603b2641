# Does `termination: {hv_tol: 1e-3, window: 20}` do the paper's budget's work
# on roads the setting was not chosen on? NSGA-II at the paper's budget and
# with the rule, the same 10 seeds, on the two hold-out road sets of
# paper.yaml (iso_c, long_wave): a stopped run is its full run's beginning,
# so "seed by seed" compares the same run cut short with itself. Not run in
# CI (about four minutes on two cores); `scripts/termination-check.py` reads
# the result.
extends: paper.yaml
name: termination
description: >
  NSGA-II (population 150, 200 generations) on the hold-out road sets iso_c
  and long_wave, 10 seeds, at the full budget and with termination: {hv_tol:
  1e-3, window: 20}: the share of the budget the rule uses and the share of
  the full run's final hypervolume it keeps, seed by seed.
algorithms:
  - nsga2: {population: 150, generations: 200}
seeds: [1, 2, 3, 4, 5, 6, 7, 8, 9, 10]
validation: null
report: {road: iso_c}
variants:
  full:
    roads: [iso_c, long_wave]
  stopping:
    roads: [iso_c, long_wave]
    algorithms:
      - nsga2: {population: 150, generations: 200, termination: {hv_tol: 1e-3, window: 20}}
