# Expected Table-1 figures of `paper`, checked by `suspension-lab check experiments/paper.yaml`.
# Improvements in percent ((baseline − design)/baseline, positive is better), with the
# largest allowed absolute difference. Regenerate with `check --update` after a
# deliberate change to the model or the optimisers, and say why in the commit.
front_rear.paper_road.nsga2.J1_improvement: {value: 2.1740, tolerance: 1}
front_rear.paper_road.nsga2.J2_improvement: {value: 1.4504, tolerance: 1}
front_rear.paper_road.nsga2.J3_improvement: {value: 2.3968, tolerance: 1}
front_rear.paper_road.nsga2.hypervolume: {value: 0.1788, tolerance: 0.005}
front_rear.paper_road.nsga3.J1_improvement: {value: 2.1693, tolerance: 1}
front_rear.paper_road.nsga3.J2_improvement: {value: 1.5279, tolerance: 1}
front_rear.paper_road.nsga3.J3_improvement: {value: 2.1015, tolerance: 1}
front_rear.paper_road.nsga3.hypervolume: {value: 0.1779, tolerance: 0.005}
front_rear.paper_road.weighted_sum_ga.J1_improvement: {value: 6.2181, tolerance: 1}
front_rear.paper_road.weighted_sum_ga.J2_improvement: {value: 0.4765, tolerance: 1}
front_rear.paper_road.weighted_sum_ga.J3_improvement: {value: 2.0342, tolerance: 1}
front_rear.paper_road.weighted_sum_ga.hypervolume: {value: 0.1766, tolerance: 0.005}
iso_c.paper_optimized.J1_improvement: {value: -25.5054, tolerance: 0.05}
iso_c.paper_optimized.J2_improvement: {value: -4.1032, tolerance: 0.05}
iso_c.paper_optimized.J3_improvement: {value: 1.8959, tolerance: 0.05}
long_wave.paper_optimized.J1_improvement: {value: 36.5534, tolerance: 0.05}
long_wave.paper_optimized.J2_improvement: {value: 11.2128, tolerance: 0.05}
long_wave.paper_optimized.J3_improvement: {value: 1.5025, tolerance: 0.05}
other_roads.iso_c.nsga2.J1_improvement: {value: 3.4469, tolerance: 1}
other_roads.iso_c.nsga2.J2_improvement: {value: 2.2388, tolerance: 1}
other_roads.iso_c.nsga2.J3_improvement: {value: 2.2748, tolerance: 1}
other_roads.iso_c.nsga2.hypervolume: {value: 0.1951, tolerance: 0.005}
other_roads.long_wave.nsga2.J1_improvement: {value: 36.1549, tolerance: 1}
other_roads.long_wave.nsga2.J2_improvement: {value: 6.4523, tolerance: 1}
other_roads.long_wave.nsga2.J3_improvement: {value: 6.1900, tolerance: 1}
other_roads.long_wave.nsga2.hypervolume: {value: 0.4258, tolerance: 0.005}
paper_road.paper_optimized.J1_improvement: {value: -29.9814, tolerance: 0.05}
paper_road.paper_optimized.J2_improvement: {value: -9.9542, tolerance: 0.05}
paper_road.paper_optimized.J3_improvement: {value: 1.8116, tolerance: 0.05}
per_wheel.paper_road.nsga2.J1_improvement: {value: 2.3536, tolerance: 1}
per_wheel.paper_road.nsga2.J2_improvement: {value: 1.5102, tolerance: 1}
per_wheel.paper_road.nsga2.J3_improvement: {value: 2.1480, tolerance: 1}
per_wheel.paper_road.nsga2.hypervolume: {value: 0.1800, tolerance: 0.005}
uniform.paper_road.nsga2.J1_improvement: {value: 1.6158, tolerance: 1}
uniform.paper_road.nsga2.J2_improvement: {value: 1.3750, tolerance: 1}
uniform.paper_road.nsga2.J3_improvement: {value: 1.2215, tolerance: 1}
uniform.paper_road.nsga2.hypervolume: {value: 0.1668, tolerance: 0.005}
