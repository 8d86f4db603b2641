# One design for more than one road: the paper's NSGA-II tuned to K = 1, 2, 4,
# 8 and 16 realisations of its road at once, and to a duty cycle (two loads ×
# three speeds × four realisations), each validated on the same 30 fresh
# realisations: how far the promise (in sample) is from the delivery (out of
# sample) as K grows. Runs as a Slurm array:
#   suspension-lab slurm experiments/robust.yaml --shards 6 --submit
extends: paper.yaml
name: robust
description: >
  The paper's NSGA-II (population 150, at most 200 generations, stopping once
  the front's hypervolume grows by less than 0.1 % over 50 generations, 5
  seeds) on the paper's road, tuned to one realisation as the paper is and to the mean over
  K = 2, 4, 8 and 16 realisations of it, and to a duty cycle of two loads ×
  three speeds × four realisations; every design validated on the same 30
  fresh realisations. The question: where does the promise (the gain in
  sample) meet the delivery (the gain on roads the optimiser never saw)?
# The paper's budget as a ceiling: each run stops once its front's
# hypervolume grew by less than 0.1 % over 50 generations (42 % of the budget
# on average here, every seed keeping at least 99.8 % of its full-budget
# hypervolume). A window of 20 costs a third less again (24-28 %) with the
# same hypervolume kept, but moves the balanced pick further: measured in the
# README's "Budgets that stop" section.
algorithms:
  - nsga2: {population: 150, generations: 200, termination: {hv_tol: 1e-3, window: 50}}
seeds: [1, 2, 3, 4, 5]
validation: {realisations: 30}
variants:
  k1:                                   # the paper's setting: one realisation
    roads: [paper_road]
  k2:
    roads: [paper_road]
    scenarios: {realisations: 2}
  k4:
    roads: [paper_road]
    scenarios: {realisations: 4}
  k8:
    roads: [paper_road]
    scenarios: {realisations: 8}
  k16:
    roads: [paper_road]
    scenarios: {realisations: 16}
  duty_cycle:                           # the driver alone or four passengers
    roads: [paper_road]                 # with luggage, at 10, 13 and 16 m/s
    scenarios:
      realisations: 4
      loads:
        - {name: driver, weight: 0.6}
        - {name: loaded, weight: 0.4, vehicle: {sprung_mass: 1850, pitch_inertia: 2450, a: 1.7, b: 2.1}}
      speeds:
        - {speed: 10, weight: 0.3}
        - {speed: 13, weight: 0.4}
        - {speed: 16, weight: 0.3}
      statistic: mean
      constraints: all
