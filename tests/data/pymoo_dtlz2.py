"""pymoo's figures for the NSGA-II/NSGA-III tests on DTLZ2, plain and scaled.

Run once (python3 tests/data/pymoo_dtlz2.py > tests/data/pymoo_dtlz2.json,
about ten minutes); tests/optimisers.rs reads the JSON. pymoo 0.6.1.5 with
each algorithm's defaults, which are the crate's: NSGA-III SBX eta 30 prob 1,
NSGA-II SBX eta 15 prob 0.9, PM eta 20 prob 1/n, eliminate_duplicates=True.
"""
import json
import sys

import numpy as np
import pymoo
from pymoo.algorithms.moo.nsga2 import NSGA2
from pymoo.algorithms.moo.nsga3 import NSGA3
from pymoo.core.problem import Problem
from pymoo.indicators.hv import HV
from pymoo.optimize import minimize
from pymoo.problems import get_problem
from pymoo.util.ref_dirs import get_reference_directions


class Scaled(Problem):
    """DTLZ2 with every objective multiplied by its factor."""

    def __init__(self, scale):
        self.inner = get_problem("dtlz2", n_var=12, n_obj=3)
        self.scale = np.asarray(scale, dtype=float)
        super().__init__(n_var=12, n_obj=3, xl=0.0, xu=1.0)

    def _evaluate(self, x, out, *args, **kwargs):
        out["F"] = self.inner.evaluate(x) * self.scale


def mean_hv(algorithm, problem, reference, seeds):
    hv = HV(ref_point=np.asarray(reference))
    values = []
    for seed in seeds:
        res = minimize(problem, algorithm(), ("n_gen", 250), seed=seed, verbose=False)
        values.append(float(hv(res.F)))
    return values


def main():
    seeds = [1, 2, 3, 4, 5]
    dirs = get_reference_directions("das-dennis", 3, n_partitions=12)
    nsga3 = lambda: NSGA3(ref_dirs=dirs, pop_size=92)
    nsga2 = lambda: NSGA2(pop_size=92)
    out = {"pymoo": pymoo.__version__, "population": 92, "generations": 250,
           "partitions": 12, "seeds": seeds, "cases": []}
    for scale in ([1.0, 1.0, 1.0], [1.0, 10.0, 100.0]):
        problem = Scaled(scale)
        reference = [1.1 * s for s in scale]
        case = {"objective_scale": scale, "hypervolume_reference": reference,
                "nsga3": mean_hv(nsga3, problem, reference, seeds),
                "nsga2": mean_hv(nsga2, problem, reference, seeds)}
        print(scale, np.mean(case["nsga3"]), np.mean(case["nsga2"]), file=sys.stderr)
        out["cases"].append(case)
    json.dump(out, sys.stdout, indent=1)
    print()


if __name__ == "__main__":
    main()
