# robust.yaml with 10 seeds a variant, so that its rank tests can decide: with
# 5 seeds a side the smallest two-sided Mann–Whitney p is 0.0079 (0.032
# after Holm over four), with 10 it is 1.1e-5. About half an hour on two
# cores, so it is its own study, meant for a Slurm array:
#   suspension-lab slurm experiments/robust10.yaml --shards 12 --submit
# (or `cargo run -- experiments/robust10.yaml` on one machine).
extends: robust.yaml
name: robust10
description: >
  robust.yaml (the paper's NSGA-II tuned to K = 1, 2, 4, 8 and 16
  realisations of the paper's road and to a duty cycle, every design
  validated on the same 30 fresh realisations) with 10 seeds a variant, so
  that the comparisons between K can reach p = 1e-5.
seeds: [1, 2, 3, 4, 5, 6, 7, 8, 9, 10]
