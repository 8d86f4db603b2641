# The paper's optimisation on its road, with enough seeds to tell the
# algorithms apart: NSGA-II, the weighted-sum GA and NSGA-III at the paper's
# budget (population 150, 200 generations) and a random search at the same
# budget as the control, 25 seeds each, compared by rank tests with Holm's
# adjustment and Vargha-Delaney effect sizes; the distance section measures
# which `termination:` setting would have done each GA's work. Not run in CI;
# its report is committed in reports/algorithms/.
extends: paper.yaml
name: algorithms
description: >
  NSGA-II, the weighted-sum GA and NSGA-III on the paper's road at the paper's
  budget (population 150, 200 generations, front/rear pairs), beside a random
  search at the same 30 150 evaluations as the control, 25 seeds each:
  enough runs for a two-sided Mann-Whitney test to tell the algorithms apart
  at the 0.05 level after Holm's adjustment, where 5 seeds cannot.
# The paper's three algorithms and the control: uniform random designs at the
# same budget (150 × 201 = 30 150 evaluations), so the comparison says what
# evolution adds over sampling on this problem.
algorithms:
  - nsga2: {population: 150, generations: 200}
  - weighted_sum_ga: {population: 150, generations: 200}
  - nsga3: {population: 150, generations: 200}
  - random_search: {evaluations: 30150}
seeds: [1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11, 12, 13, 14, 15, 16, 17, 18, 19, 20, 21, 22, 23, 24, 25]
variants:
  front_rear: {roads: [paper_road], reference: {grid: 20}}   # and how close each gets to the best front found
