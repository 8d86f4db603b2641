# Expected Table-1 figures of `quick`, checked by `suspension-lab check experiments/quick.yaml`.
# Improvements in percent ((baseline − design)/baseline, positive is better), with the
# largest allowed absolute difference. Regenerate with `check --update` after a
# deliberate change to the model or the optimisers, and say why in the commit.
front_rear.paper_road.nsga2.J1_improvement: {value: 2.7086, tolerance: 1}
front_rear.paper_road.nsga2.J2_improvement: {value: 1.3540, tolerance: 1}
front_rear.paper_road.nsga2.J3_improvement: {value: 1.2454, tolerance: 1}
front_rear.paper_road.nsga2.hypervolume: {value: 0.1699, tolerance: 0.005}
front_rear.paper_road.nsga3.J1_improvement: {value: 2.0896, tolerance: 1}
front_rear.paper_road.nsga3.J2_improvement: {value: 0.8330, tolerance: 1}
front_rear.paper_road.nsga3.J3_improvement: {value: 2.2098, tolerance: 1}
front_rear.paper_road.nsga3.hypervolume: {value: 0.1668, tolerance: 0.005}
front_rear.paper_road.weighted_sum_ga.J1_improvement: {value: 1.6799, tolerance: 1}
front_rear.paper_road.weighted_sum_ga.J2_improvement: {value: -0.2987, tolerance: 1}
front_rear.paper_road.weighted_sum_ga.J3_improvement: {value: 0.6503, tolerance: 1}
front_rear.paper_road.weighted_sum_ga.hypervolume: {value: 0.1564, tolerance: 0.005}
iso_c.paper_optimized.J1_improvement: {value: -25.5054, tolerance: 0.05}
iso_c.paper_optimized.J2_improvement: {value: -4.1032, tolerance: 0.05}
iso_c.paper_optimized.J3_improvement: {value: 1.8959, tolerance: 0.05}
long_wave.paper_optimized.J1_improvement: {value: 36.5534, tolerance: 0.05}
long_wave.paper_optimized.J2_improvement: {value: 11.2128, tolerance: 0.05}
long_wave.paper_optimized.J3_improvement: {value: 1.5025, tolerance: 0.05}
other_roads.iso_c.nsga2.J1_improvement: {value: 3.4765, tolerance: 1}
other_roads.iso_c.nsga2.J2_improvement: {value: 1.1471, tolerance: 1}
other_roads.iso_c.nsga2.J3_improvement: {value: 2.7182, tolerance: 1}
other_roads.iso_c.nsga2.hypervolume: {value: 0.1816, tolerance: 0.005}
other_roads.long_wave.nsga2.J1_improvement: {value: 34.9826, tolerance: 1}
other_roads.long_wave.nsga2.J2_improvement: {value: 6.9855, tolerance: 1}
other_roads.long_wave.nsga2.J3_improvement: {value: 6.0763, tolerance: 1}
other_roads.long_wave.nsga2.hypervolume: {value: 0.3837, tolerance: 0.005}
paper_road.paper_optimized.J1_improvement: {value: -29.9814, tolerance: 0.05}
paper_road.paper_optimized.J2_improvement: {value: -9.9542, tolerance: 0.05}
paper_road.paper_optimized.J3_improvement: {value: 1.8116, tolerance: 0.05}
per_wheel.paper_road.nsga2.J1_improvement: {value: 1.0755, tolerance: 1}
per_wheel.paper_road.nsga2.J2_improvement: {value: 1.4352, tolerance: 1}
per_wheel.paper_road.nsga2.J3_improvement: {value: 2.3716, tolerance: 1}
per_wheel.paper_road.nsga2.hypervolume: {value: 0.1537, tolerance: 0.005}
uniform.paper_road.nsga2.J1_improvement: {value: 2.3949, tolerance: 1}
uniform.paper_road.nsga2.J2_improvement: {value: 1.2815, tolerance: 1}
uniform.paper_road.nsga2.J3_improvement: {value: 1.2006, tolerance: 1}
uniform.paper_road.nsga2.hypervolume: {value: 0.1659, tolerance: 0.005}
