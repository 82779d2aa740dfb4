# Scenario 5, Offline RT for task transfer (Algorithm 2d): 3v2 rbf -> 4v3 rbf, against 4v3 rbf
# without transfer. Paper (our copy): 5 simulator hours in 3v2; the final 20,000 tuples saved
# (about 2 simulator hours); 4v3 initialised offline with 5 passes over the mapped tuples; better
# than no-transfer until 31 simulator hours; 7.0 s reached in 26 h without transfer and 17 h in
# total with ORT. We read "final 20,000 tuples" as recorded during the last part of training:
# 3 h of training, then recording while still learning (about 2 h), about 5 h in all.
name: ort_task_transfer
description: >-
  Sarsa/rbf keepers learn 3v2 for 3 simulated hours and keep learning while their last 20,000
  experience tuples are recorded; the tuples are mapped into 4v3 with the standard inter-task
  mapping (K4 -> K3, T3 -> T2, Pass3 -> Pass2), a 4v3 rbf is trained offline for 5 passes, then
  learns 4v3 on-line for 40 hours, against 4v3 rbf from scratch.
trials: 10
seed: 0
block_hours: 1.0
threshold_s: 7.0          # the paper's threshold
alpha: 0.05
arms:
  - name: rbf3v2_to_rbf4v3
    source: {representation: rbf, task: 3v2, hours: 3.0}
    collect: {tuples: 20000, learning: true}
    method: task
    method_params: {passes: 5, mapping: 3v2_to_4v3, holdout: 0.0}   # paper: 5 passes
    # 20 m: the framework's default for any team size (many papers used a larger 4v3 region)
    target: {representation: rbf, task: 4v3, region_size_m: 20.0, hours: 40.0}
  - name: rbf4v3
    target: {representation: rbf, task: 4v3, region_size_m: 20.0, hours: 40.0}
comparisons:
  - {transfer: rbf3v2_to_rbf4v3, baseline: rbf4v3}
claims:
  - text: "ORT learners better than learning without transfer until 31 simulator hours"
    metric: better_until_h
    paper: 31.0
  - text: "7.0 s in 17 h total with ORT (source included) against 26 h without transfer"
    metric: threshold_total_h
    paper: 17.0
  - text: "ORT reduces the target-task training time"
    metric: threshold_target_h
quick:
  trials: 2
  block_hours: 0.05
  arms:
    rbf3v2_to_rbf4v3:
      source: {hours: 0.1}
      collect: {tuples: 300}
      method_params: {passes: 1}
      target: {hours: 0.1}
    rbf4v3: {target: {hours: 0.1}}
