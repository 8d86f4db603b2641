# The optimisers on problems with known Pareto fronts, at the budget of the
# published comparisons (population 100, 250 generations, 5 seeds): the report
# shows each front against the true one, hypervolumes and IGD.
name: validate
description: >
  NSGA-II, the weighted-sum GA and NSGA-III on ZDT1, ZDT2, ZDT3 (30 variables)
  and DTLZ2 (3 objectives, 12 variables), population 100 for 250 generations, 5
  seeds; and NSGA-III against NSGA-II on DTLZ2 at pymoo's setting, population 92
  with 91 reference directions (pymoo: 0.7441 and 0.694). Reference point 1.1
  in every objective; the true fronts' hypervolumes are 0.8767, 0.5433, 1.3318
  and 0.8074.
problem: zdt1
algorithms:
  - nsga2: {population: 100, generations: 250}
  - weighted_sum_ga: {population: 100, generations: 250}
  - nsga3: {population: 100, generations: 250}
seeds: [1, 2, 3, 4, 5]
variants:
  zdt1: {}
  zdt2: {problem: zdt2}
  zdt3: {problem: zdt3}
  dtlz2: {problem: dtlz2}
  dtlz2_pymoo:                          # pymoo's NSGA-III setting
    problem: dtlz2
    algorithms:
      - nsga2: {population: 92, generations: 250}
      - nsga3: {population: 92, generations: 250, partitions: 12}
