# A sensitivity run, not a claim of the paper: does NEAT's 10 s plateau in the paper-scale
# scenario (docs/results.md, "The NEAT claims at the paper's horizons") come from the number of
# episodes each genome's fitness is averaged over? Hold times have a standard deviation near
# 7.5 s, so 5 episodes give a fitness standard error near 3 s and selection may follow luck.
# Two NEAT-from-scratch arms, equal simulated training hours, 5 against 25 episodes per genome,
# curves from each generation's champion played greedily (the paper's protocol) over 200
# episodes instead of 1,000: a point's standard error is then about 0.5 s, and the run costs
# half (at 1,000 the 5-episode arm's champion episodes are about 2.8 times its training hours).
# Our copy of the paper does not give its episodes per genome. Run it by path:
#   ros2 run keepaway experiment \
#     transfer_tools/experiments/scenarios/paper_scale/neat_episodes_per_genome.yaml --out DIR
name: neat_episodes_per_genome
description: >-
  NEAT from scratch (population 100, one population shared by the keepers) for 300 simulated
  hours, each genome's fitness the mean hold time over 5 episodes (this project's default)
  against 25 episodes; each generation's champion is evaluated over 200 episodes.
trials: 10
seed: 0
block_hours: 10.0
threshold_s: 14.0
alpha: 0.05
champion_episodes: 200
arms:
  - name: neat_ep25
    target: {representation: neat, task: 3v2, hours: 300.0, shared: true,
             population_parallel: true, params: {episodes_per_genome: 25}}
  - name: neat_ep5
    target: {representation: neat, task: 3v2, hours: 300.0, shared: true,
             population_parallel: true, params: {episodes_per_genome: 5}}
comparisons:
  - {transfer: neat_ep25, baseline: neat_ep5}
quick:
  trials: 2
  block_hours: 0.1
  champion_episodes: 3
  arms:
    neat_ep25: {target: {hours: 0.3, params: {pop_size: 10, episodes_per_genome: 5}}}
    neat_ep5: {target: {hours: 0.3, params: {pop_size: 10, episodes_per_genome: 1}}}
