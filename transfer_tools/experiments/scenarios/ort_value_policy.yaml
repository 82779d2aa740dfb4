# Scenario 4, Offline RT value -> policy (Algorithm 2b) in 3v2: rbf -> neat, against neat
# without transfer. Paper (our copy): rbf trained 20 simulator hours; one keeper records 1,000
# (s, a) tuples (about 0.1 h); 100 policies evolved offline for 100 generations, fitness = number
# of matched actions; NEAT with RT reaches 14.0 s in under 100 h total against about 700 h
# without, best average 15.0 s. The paper trains NEAT for 500 h; our 60-minute budget for 10
# trials on 2 cores allows far less (target hours below), so the 700 h claim cannot be checked.
name: ort_value_policy
description: >-
  Sarsa/rbf keepers learn 20 simulated hours; keeper 0 then records 1,000 greedy (s, a) tuples;
  a 100-genome NEAT population evolves offline for 100 generations to reproduce those actions,
  then evolves on-line (one population shared by the keepers), against NEAT from scratch.
trials: 10
seed: 0
block_hours: 2.0          # NEAT generations are about 0.7 h long: 2 h blocks smooth them
threshold_s: 14.0         # the paper's threshold
alpha: 0.05
champion_episodes: 1000   # paper: each generation's champion evaluated for 1,000 episodes
arms:
  - name: rbf_to_neat
    source: {representation: rbf, task: 3v2, hours: 20.0}          # paper
    collect: {tuples: 1000, learning: false, keepers: [0]}         # paper: one keeper, 1,000
    method: value_to_policy
    method_params: {generations: 100, holdout: 0.0}   # paper: 100 generations, all tuples
    target: {representation: neat, task: 3v2, hours: 40.0, shared: true}   # budget, not paper
  - name: neat
    target: {representation: neat, task: 3v2, hours: 40.0, shared: true}
comparisons:
  - {transfer: rbf_to_neat, baseline: neat}
claims:
  - text: "NEAT players utilizing RT outperform NEAT players learning without transfer"
    metric: starts_higher
  - text: "the difference is statistically significant for all points graphed (to 500 h)"
    metric: better_until_h
    paper: 500.0
  - text: "reaching 14.0 s takes under 100 h in total with ORT, about 700 h without"
    metric: threshold_total_h
    paper: 100.0
    paper_is_bound: true      # "less than 100 simulator hours"
  - text: "without transfer, NEAT takes approximately 700 simulator hours to reach 14.0 s"
    metric: baseline_threshold_h
    paper: 700.0              # a 40 h run cannot tell: see paper_scale/ort_value_policy_paper.yaml
  - text: >-
      the best learned average performance with ORT, 15.0 s, is better than the best of NEAT
      learning without transfer (in 1,000 simulator hours)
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
    neat: {target: {hours: 0.2, params: {pop_size: 10, episodes_per_genome: 1}}}
