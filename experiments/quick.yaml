# experiments/paper.yaml at a budget that runs in seconds, for tests and CI: the
# same roads, variants, designs and comparisons. Its expectations for `check`
# are in quick.expected.yaml.
extends: paper.yaml
name: quick
description: >
  The paper's study (experiments/paper.yaml) at a budget that runs in seconds:
  population 24, 10 generations, 2 seeds instead of 150 × 200 × 5. Its numbers
  guard the pipeline, not the paper's claims.
algorithms:
  - nsga2: {population: 24, generations: 10}
  - weighted_sum_ga: {population: 24, generations: 10}
  - nsga3: {population: 24, generations: 10}
seeds: [1, 2]
validation: {realisations: 3}
