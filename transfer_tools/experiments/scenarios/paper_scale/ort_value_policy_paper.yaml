# Scenario 4 at the paper's horizons (issue 14): ORT value -> policy (Algorithm 2b), rbf -> neat,
# 500 simulated hours of on-line NEAT after transfer (Figure 5's x axis) and a no-transfer arm
# run to 1,000 h, so that "about 700 h to 14.0 s without transfer", "under 100 h in total with
# ORT" and "best 15.0 s, better than NEAT without transfer in 1,000 h" can be read off.
# On-line NEAT plays each generation's genomes at once in the kernel (population_parallel: genome
# j on a game of its own; the same algorithm as turn-taking on one game, 2-2.7x faster:
# docs/benchmarks.md, "Population-parallel NEAT").
# Not shipped as a named scenario (run it by path): one trial is about 1,500 simulated hours of
# NEAT plus each generation's champion over 1,000 episodes (about 2.8x a generation's own
# cycles, played in the batched kernel), i.e. several CPU hours per trial on this project's
# 2-core machines (docs/results.md, "The NEAT claims at the paper's horizons"). Use --ray on a
# cluster, or --limit to run it in pieces (finished trials are kept). From a checkout:
#   ros2 run keepaway experiment \
#     transfer_tools/experiments/scenarios/paper_scale/ort_value_policy_paper.yaml --out DIR
name: ort_value_policy_paper
description: >-
  Sarsa/rbf keepers learn 20 simulated hours; keeper 0 then records 1,000 greedy (s, a) tuples;
  a 100-genome NEAT population evolves offline for 100 generations to reproduce those actions,
  then evolves on-line for 500 hours (one population shared by the keepers), against NEAT from
  scratch for 1,000 hours; each generation's champion is evaluated over 1,000 episodes.
trials: 10
seed: 0
block_hours: 10.0         # Figure 5 has a point about every 10 h ("except for 490 simulator hours")
threshold_s: 14.0         # the paper's threshold
alpha: 0.05
champion_episodes: 1000   # paper: each generation's champion evaluated for 1,000 episodes
arms:
  - name: rbf_to_neat
    source: {representation: rbf, task: 3v2, hours: 20.0}          # paper
    collect: {tuples: 1000, learning: false, keepers: [0]}         # paper: one keeper, 1,000
    method: value_to_policy
    method_params: {generations: 100, holdout: 0.0}   # paper: 100 generations, all tuples
    target: {representation: neat, task: 3v2, hours: 500.0, shared: true,    # Figure 5: 500 h
             population_parallel: true}
  - name: neat
    target: {representation: neat, task: 3v2, hours: 1000.0, shared: true,   # paper: 1,000 h
             population_parallel: true}
comparisons:
  - {transfer: rbf_to_neat, baseline: neat}
claims:
  - text: "NEAT players utilizing RT outperform NEAT players learning without transfer"
    metric: starts_higher
  - text: "the difference is statistically significant for all points graphed (to 500 h)"
    metric: better_until_h
    paper: 500.0
  - text: "reaching 14.0 s takes under 100 h in total with ORT"
    metric: threshold_total_h
    paper: 100.0
    paper_is_bound: true      # "less than 100 simulator hours"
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
    rbf_to_neat:
      source: {hours: 0.2}
      collect: {tuples: 200}
      method_params: {generations: 3}
      target: {hours: 0.2, params: {pop_size: 10, episodes_per_genome: 1}}
    neat: {target: {hours: 0.4, params: {pop_size: 10, episodes_per_genome: 1}}}
