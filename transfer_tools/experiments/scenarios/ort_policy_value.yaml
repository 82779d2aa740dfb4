# Scenario 3, Offline RT policy -> value (Algorithm 2c) in 3v2: neat -> rbf, against rbf
# without transfer. Paper (our copy): "1,000s" of recorded NEAT tuples, non-chosen actions get
# 0.9 x Q(s, chosen), RT keepers start much higher, dip, and stay significantly better until
# about 7 simulator hours. The NEAT training time and tuple count are our choices.
name: ort_policy_value
description: >-
  NEAT keepers (one shared population, 100 genomes) evolve on-line for 30 simulated hours; the
  champion then plays while 10,000 (s, a, r) tuples are recorded; each decision's return to the
  episode end trains an rbf target offline (chosen action -> return, the others -> 0.9 x return),
  which then learns on-line for 20 hours, against rbf from scratch.
trials: 10
seed: 0
block_hours: 1.0
threshold_s: 12.0         # our choice, fixed before any full run (none in our copy)
alpha: 0.05
arms:
  - name: neat_to_rbf
    source: {representation: neat, task: 3v2, hours: 30.0, shared: true}  # choice
    collect: {tuples: 10000, learning: false}    # "1,000s of tuples": our choice 10,000
    method: policy_to_value
    method_params: {passes: 3, factor: 0.9, holdout: 0.0}   # 0.9: the paper's; passes: ours
    target: {representation: rbf, task: 3v2, hours: 20.0}
  - name: rbf
    target: {representation: rbf, task: 3v2, hours: 20.0}
comparisons:
  - {transfer: neat_to_rbf, baseline: rbf}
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
    neat_to_rbf:
      source: {hours: 0.2, params: {pop_size: 10, episodes_per_genome: 1}}
      collect: {tuples: 300}
      method_params: {passes: 1}
      target: {hours: 0.1}
    rbf: {target: {hours: 0.1}}
