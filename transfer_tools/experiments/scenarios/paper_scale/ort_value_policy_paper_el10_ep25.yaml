# ort_value_policy_paper.yaml with one change to NEAT (ours, not the paper's: our copy of the
# paper does not give its NEAT settings): elitism 10 and 25 episodes per genome in both arms,
# on-line and offline. docs/results.md, "Why NEAT levels off", found that with our defaults
# (neat-python's usual elitism 2 and 5 episodes per genome) the population's best genome rarely
# survives a generation and the champions level off near 10 s, while this change climbs to about
# 13-14 s in 300 h (neat_elitism_episodes.yaml). This asks whether, so configured, the paper's
# NEAT numbers are reached at its horizons: the paper's champion protocol (each generation's
# champion over 1,000 episodes), the transfer arm for 500 h after transfer, the no-transfer arm
# to 1,000 h; the same claims as ort_value_policy_paper.yaml.
# With 25 episodes per genome a generation is about 7-9 simulated hours, so there are about a
# fifth as many champion evaluations as in ort_value_policy_paper.yaml: one trial of both arms
# is about 25 CPU minutes on this project's 2-core machines. Run it by path:
#   ros2 run keepaway experiment \
#     transfer_tools/experiments/scenarios/paper_scale/ort_value_policy_paper_el10_ep25.yaml \
#     --out DIR
name: ort_value_policy_paper_el10_ep25
description: >-
  ort_value_policy_paper with NEAT elitism 10 and 25 episodes per genome in both arms: Sarsa/rbf
  keepers learn 20 simulated hours; keeper 0 records 1,000 greedy (s, a) tuples; a 100-genome
  NEAT population evolves offline for 100 generations to reproduce those actions, then on-line
  for 500 hours, against NEAT from scratch for 1,000 hours; each generation's champion is
  evaluated over 1,000 episodes.
trials: 10
seed: 0
block_hours: 10.0
threshold_s: 14.0
alpha: 0.05
champion_episodes: 1000
arms:
  - name: rbf_to_neat_el10_ep25
    source: {representation: rbf, task: 3v2, hours: 20.0}
    collect: {tuples: 1000, learning: false, keepers: [0]}
    method: value_to_policy
    method_params: {generations: 100, holdout: 0.0}
    target: {representation: neat, task: 3v2, hours: 500.0, shared: true,
             population_parallel: true, params: {episodes_per_genome: 25, elitism: 10}}
  - name: neat_el10_ep25
    target: {representation: neat, task: 3v2, hours: 1000.0, shared: true,
             population_parallel: true, params: {episodes_per_genome: 25, elitism: 10}}
comparisons:
  - {transfer: rbf_to_neat_el10_ep25, baseline: neat_el10_ep25}
claims:
  - text: "NEAT players utilizing RT outperform NEAT players learning without transfer"
    metric: starts_higher
  - text: "the difference is statistically significant for all points graphed (to 500 h)"
    metric: better_until_h
    paper: 500.0
  - text: "reaching 14.0 s takes under 100 h in total with ORT"
    metric: threshold_total_h
    paper: 100.0
    paper_is_bound: true
  - text: "without transfer, NEAT takes approximately 700 simulator hours to reach 14.0 s"
    metric: baseline_threshold_h
    paper: 700.0
  - text: >-
      the best learned average performance with ORT, 15.0 s, is better than the best of NEAT
      learning without transfer in 1,000 simulator hours
    metric: best_block_s
    paper: 15.0
quick:
  trials: 2
  block_hours: 0.1
  champion_episodes: 3
  arms:
    rbf_to_neat_el10_ep25:
      source: {hours: 0.2}
      collect: {tuples: 200}
      method_params: {generations: 3}
      target: {hours: 0.2, params: {pop_size: 10, episodes_per_genome: 2, elitism: 3}}
    neat_el10_ep25: {target: {hours: 0.4, params: {pop_size: 10, episodes_per_genome: 2, elitism: 3}}}
