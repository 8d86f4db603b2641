# The paper's optimisation on its road, with enough seeds to tell the
# algorithms apart: NSGA-II, the weighted-sum GA and NSGA-III at the paper's
# budget (population 150, 200 generations), 25 seeds each, compared by rank
# tests with Holm's adjustment and Vargha-Delaney effect sizes. Not run in CI
# (about five minutes on two cores); its report is committed in
# reports/algorithms/.
extends: paper.yaml
name: algorithms
description: >
  NSGA-II, the weighted-sum GA and NSGA-III on the paper's road at the paper's
  budget (population 150, 200 generations, front/rear pairs), 25 seeds each:
  enough runs for a two-sided Mann-Whitney test to tell the algorithms apart
  at the 0.05 level after Holm's adjustment, where 5 seeds cannot.
seeds: [1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11, 12, 13, 14, 15, 16, 17, 18, 19, 20, 21, 22, 23, 24, 25]
variants:
  front_rear: {roads: [paper_road], reference: {grid: 20}}   # and how close each gets to the best front found
