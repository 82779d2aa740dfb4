# A sensitivity run, not a claim of the paper: docs/results.md, "Why NEAT levels off", found that
# with our NEAT defaults (neat-python's usual values: elitism 2, 5 episodes per genome) the
# population's best genome rarely survives a generation, and that elitism 10 with 25 episodes
# per genome climbs to about 13 s in 300 h (5 seeds, checkpoints). This runs the same change
# under the experiment runner's champion protocol against the paper-scale baseline's settings:
# NEAT from scratch for 300 h, each generation's champion over 200 greedy episodes (as in
# neat_episodes_per_genome.yaml). Our copy of the paper does not give its NEAT settings.
# Run it by path:
#   ros2 run keepaway experiment \
#     transfer_tools/experiments/scenarios/paper_scale/neat_elitism_episodes.yaml --out DIR
name: neat_elitism_episodes
description: >-
  NEAT from scratch (population 100, one population shared by the keepers) for 300 simulated
  hours with elitism 10 and 25 episodes per genome, against this project's defaults (elitism 2,
  5 episodes); each generation's champion is evaluated over 200 episodes.
trials: 10
seed: 0
block_hours: 10.0
threshold_s: 14.0
alpha: 0.05
champion_episodes: 200
arms:
  - name: neat_el10_ep25
    target: {representation: neat, task: 3v2, hours: 300.0, shared: true,
             population_parallel: true, params: {episodes_per_genome: 25, elitism: 10}}
  - name: neat_ep5
    target: {representation: neat, task: 3v2, hours: 300.0, shared: true,
             population_parallel: true, params: {episodes_per_genome: 5}}
comparisons:
  - {transfer: neat_el10_ep25, baseline: neat_ep5}
quick:
  trials: 2
  block_hours: 0.1
  champion_episodes: 3
  arms:
    neat_el10_ep25: {target: {hours: 0.3, params: {pop_size: 10, episodes_per_genome: 5, elitism: 3}}}
    neat_ep5: {target: {hours: 0.3, params: {pop_size: 10, episodes_per_genome: 1}}}
