# The offline keeper node: its ROS parameters with their defaults (written by
# scripts/write_param_files.py).
# Use: ros2 run keepaway offline_keeper --ros-args --params-file $(ros2 pkg prefix
# keepaway)/share/keepaway/config/offline_keeper.yaml
# An explicit command-line flag wins over a value from this file.
/**:
  ros__parameters:
    # transfer method (transfer_tools.methods.registry.METHODS) [read-only]
    method: value_to_value
    # target representation name [read-only]
    target: rbf
    # target parameters (JSON object; "" = {}) [read-only]
    target_params: ''
    # target task ("" = the experience's, else the source's, else 3v2) [read-only]
    target_task: ''
    # target region side, m (0 = the experience's, else the source's, else 20) [read-only]
    region_size_m: 0.0
    # method parameters (JSON object; "" = {}) [read-only]
    params: ''
    # inter-task mapping file or bundled name (task methods) [read-only]
    mapping: ''
    # source checkpoint (.npz) or the name of the representation that must have acted [read-only]
    source: ''
    # seed of the target [read-only]
    seed: 0
    # agents whose experience topics are subscribed [read-only]
    agents: [keeper_0]
    # only tuples of these episodes (inclusive) (FIRST:LAST; "" = all) [read-only]
    episodes: ''
    # only the last N tuples (0: all) [read-only]
    last: 0
    # checkpoint to write; "" = checkpoints/<agent>_<method>.npz [read-only]
    out: ''
    # give up after this many seconds without a tuple and without the end marker (0: never)
    # [changeable at run time]
    idle_timeout_s: 0.0
    # after the end marker, wait this long for tuples it counts that did not arrive yet
    # [changeable at run time]
    end_grace_s: 10.0
