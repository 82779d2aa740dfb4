# Scenario 2, Offline RT value -> value (Algorithm 2a) in 3v2: cmac -> rbf and cmac -> nn, each
# against its target learning without transfer. Our copy lacks this experiment's pages: the
# source time, tuple count and offline passes are our documented choices.
name: ort_value_value
description: >-
  Sarsa/cmac keepers learn 10 simulated hours, then act greedily while recording 20,000
  (s, a, Q(s, .)) tuples; an rbf (or nn) target is trained offline to predict the recorded Q of
  every action and then learns on-line for 20 hours, against the same target from scratch.
trials: 10
seed: 0
block_hours: 1.0
threshold_s: 12.0         # our choice, fixed before any full run (none in our copy)
alpha: 0.05
arms:
  - name: cmac_to_rbf
    source: {representation: cmac, task: 3v2, hours: 10.0}   # choice
    collect: {tuples: 20000, learning: false}                # choice: the count 2d uses
    method: value_to_value
    method_params: {passes: 3, holdout: 0.0}   # choice: 3 passes; train on all tuples
    target: {representation: rbf, task: 3v2, hours: 20.0}
  - name: rbf
    target: {representation: rbf, task: 3v2, hours: 20.0}
  - name: cmac_to_nn
    source: {representation: cmac, task: 3v2, hours: 10.0}   # same seed: same source as above
    collect: {tuples: 20000, learning: false}
    method: value_to_value
    method_params: {passes: 3, holdout: 0.0}
    target: {representation: nn, task: 3v2, hours: 20.0}
  - name: nn
    target: {representation: nn, task: 3v2, hours: 20.0}
comparisons:
  - {transfer: cmac_to_rbf, baseline: rbf}
  - {transfer: cmac_to_nn, baseline: nn}
claims:
  - text: "RT improves agent performance relative to learning without transfer (rbf target)"
    metric: starts_higher
    comparison: 0
  - text: "RT improves agent performance relative to learning without transfer (nn target)"
    metric: starts_higher
    comparison: 1
  - text: "transfer reduces the target-task training time to a threshold (rbf target)"
    metric: threshold_target_h
    comparison: 0
quick:
  trials: 2
  block_hours: 0.05
  arms:
    cmac_to_rbf: {source: {hours: 0.1}, collect: {tuples: 300}, method_params: {passes: 1},
                  target: {hours: 0.1}}
    rbf: {target: {hours: 0.1}}
    cmac_to_nn: {source: {hours: 0.1}, collect: {tuples: 300}, method_params: {passes: 1},
                 target: {hours: 0.1}}
    nn: {target: {hours: 0.1}}
