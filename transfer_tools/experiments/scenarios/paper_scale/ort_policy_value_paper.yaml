# Scenario 3 with a NEAT source as strong as the paper's (issue 14): ORT policy -> value
# (Algorithm 2c), neat -> rbf, against rbf without transfer. Our copy of the paper does not say
# how long its NEAT source learned; its Figure 5 has NEAT without transfer at 14.0 s after
# about 700 simulated hours, so the source here evolves for 700 h (ort_policy_value.yaml: 30 h,
# a population mean of 6-7 s). With our NEAT defaults NEAT stays near 10 s to 1,000 h
# (docs/results.md, "The NEAT claims at the paper's horizons"); with elitism 10 and 25 episodes
# per genome (ours, not the paper's settings) it reaches 14.0 s at about 240 h and about 15.5 s
# at 700 h, so the source uses those. The rest is ort_policy_value.yaml: the source's champion
# plays while 10,000 (s, a, r) tuples are recorded, each decision's return trains an rbf target
# offline (the chosen action -> return, the others -> 0.9 x return), which then learns on-line
# for 20 hours, against rbf from scratch.
# Not shipped by name (run it by path):
#   ros2 run keepaway experiment \
#     transfer_tools/experiments/scenarios/paper_scale/ort_policy_value_paper.yaml --out DIR
name: ort_policy_value_paper
description: >-
  A 100-genome NEAT population (shared by the keepers, elitism 10, 25 episodes per genome)
  evolves on-line for 700 simulated hours; its champion then plays while 10,000 (s, a, r) tuples
  are recorded; each decision's return to the episode end trains an rbf target offline (chosen
  action -> return, the others -> 0.9 x return), which then learns on-line for 20 hours, against
  rbf from scratch.
trials: 10
seed: 0
block_hours: 1.0
threshold_s: 12.0         # as ort_policy_value.yaml (our choice; none in our copy)
alpha: 0.05
arms:
  - name: neat700_to_rbf
    source: {representation: neat, task: 3v2, hours: 700.0, shared: true,
             population_parallel: true, params: {episodes_per_genome: 25, elitism: 10}}
    collect: {tuples: 10000, learning: false}
    method: policy_to_value
    method_params: {passes: 3, factor: 0.9, holdout: 0.0}
    target: {representation: rbf, task: 3v2, hours: 20.0}
  - name: rbf
    target: {representation: rbf, task: 3v2, hours: 20.0}
comparisons:
  - {transfer: neat700_to_rbf, baseline: rbf}
claims:
  - text: >-
      RBF players using RT from learned NEAT representations initially have a much higher
      performance
    metric: starts_higher
    paper: null
  - text: "RT statistically better than learning without transfer until 7 simulator hours"
    metric: better_until_h
    paper: 7.0
quick:
  trials: 2
  block_hours: 0.05
  arms:
    neat700_to_rbf:
      source: {hours: 0.3, params: {pop_size: 10, episodes_per_genome: 2, elitism: 3}}
      collect: {tuples: 300}
      method_params: {passes: 1}
      target: {hours: 0.1}
    rbf: {target: {hours: 0.1}}
