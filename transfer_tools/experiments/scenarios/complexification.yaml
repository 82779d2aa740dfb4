# Scenario 1, Complexification (Algorithm 1) in 3v2: cmac -> cmac2d on-line, against cmac alone
# and cmac2d alone. Our copy of the paper lacks this experiment's pages (keepaway.md), so every
# number below is our documented choice, not the paper's setting.
name: complexification
description: >-
  Keepers learn with independent tilings (cmac) for 5 simulated hours, then switch on-line to
  conjunctive pairwise tilings (cmac2d) whose unset weights are filled, as they are first needed,
  with the average of the cmac weights used for the same Q(s, a). Compared with cmac alone and
  cmac2d alone over the same 30 hours of total training.
trials: 10                # the paper's usual trial count for its curves
seed: 0
block_hours: 1.0          # one point per simulated hour
threshold_s: 14.0         # our choice (none in our copy): above hand-coded, below cmac's plateau
alpha: 0.05
arms:
  - name: cmac_to_cmac2d
    source: {representation: cmac, task: 3v2, hours: 5.0}     # choice: the switch after 5 h
    method: complexify
    method_params: {rule: average}   # Algorithm 1: the mean of the source weights W
    target: {representation: cmac2d, task: 3v2, hours: 25.0}  # 5 + 25 = 30 h in total
  - name: cmac
    target: {representation: cmac, task: 3v2, hours: 30.0}
  - name: cmac2d
    target: {representation: cmac2d, task: 3v2, hours: 30.0}
comparisons:
  - {transfer: cmac_to_cmac2d, baseline: cmac2d}
  - {transfer: cmac_to_cmac2d, baseline: cmac}
claims:
  - text: "fast initial training without suffering decreased asymptotic performance (vs cmac2d)"
    metric: final_not_worse
    comparison: 0
  - text: "Complexification reduces the total training time (vs the conjunctive target alone)"
    metric: threshold_total_h
    comparison: 0
  - text: "the switched learner is not worse at the end than the simple representation alone"
    metric: final_not_worse
    comparison: 1
quick:                    # CI smoke variant: shows the pipeline runs, not the paper's result
  trials: 2
  block_hours: 0.05
  arms:
    cmac_to_cmac2d: {source: {hours: 0.1}, target: {hours: 0.1}}
    cmac: {target: {hours: 0.2}}
    cmac2d: {target: {hours: 0.2}}
