#!/usr/bin/env python3
"""Reads results/termination/ (experiments/termination.yaml) and prints, per
road set and seed, the share of the budget the `stopping` variant's run used
and the share of the `full` run's final hypervolume it kept: the outside
check of issue 34 ("at most half the budget on average, no seed above three
quarters, at least 99 % of the full run's final hypervolume, seed by seed").
Needs pyarrow (`pip install pyarrow`)."""

import sys
from collections import defaultdict

import pyarrow.parquet as pq

folder = sys.argv[1] if len(sys.argv) > 1 else "results/termination"
t = pq.read_table(f"{folder}/generations.parquet").to_pydict()
last = defaultdict(lambda: (-1, 0, 0.0))
for v, road, seed, g, e, hv in zip(
    t["variant"], t["road"], t["seed"], t["generation"], t["evaluations"], t["hypervolume"]
):
    if g > last[(v, road, seed)][0]:
        last[(v, road, seed)] = (g, e, hv)
ok = True
for road in sorted({k[1] for k in last}):
    seeds = sorted(k[2] for k in last if k[0] == "full" and k[1] == road)
    budget = max(last[("full", road, s)][1] for s in seeds)
    shares, kept = [], []
    print(f"{road}: seed, stopped at generation, share of the budget, share of the full run's final hypervolume")
    for s in seeds:
        g, e, hv = last[("stopping", road, s)]
        full_hv = last[("full", road, s)][2]
        shares.append(e / budget)
        kept.append(hv / full_hv)
        print(f"  {s:>2}  {g:>3}  {100 * e / budget:5.1f} %  {100 * hv / full_hv:7.3f} %")
    mean = sum(shares) / len(shares)
    print(f"  mean share {100 * mean:.1f} %, largest {100 * max(shares):.1f} %, least kept {100 * min(kept):.3f} %")
    ok &= mean <= 0.5 and max(shares) <= 0.75 and min(kept) >= 0.99
print("holds" if ok else "does not hold")
sys.exit(0 if ok else 1)
