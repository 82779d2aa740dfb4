# Every keeper node (/** : each keeper names itself by its agent): its ROS parameters with their
# defaults (written by scripts/write_param_files.py).
# Use: ros2 run keepaway keeper --ros-args --params-file $(ros2 pkg prefix
# keepaway)/share/keepaway/config/keeper.yaml
# An explicit command-line flag wins over a value from this file.
/**:
  ros__parameters:
    # agent id keeper_<k>: picks the topics and the seed [read-only]
    # agent: keeper_0
    # NvM task name [read-only]
    task: 3v2
    # side of the square region (m) [read-only]
    region_size_m: 20.0
    # registered representation name (a change swaps in a fresh one) [changeable at run time]
    representation: cmac
    # JSON object of representation parameters (a change swaps in a fresh representation)
    # [changeable at run time]
    params: ''
    # run seed; the keeper's own seed is derived from it and k as in the in-process trainer
    # [read-only]
    seed: 0
    # act with this benchmark policy instead of learning (hand_coded, random, always_hold)
    # [read-only]
    policy: ''
    # start from this checkpoint [read-only]
    checkpoint: ''
    # default checkpoint path (save service, shutdown); "" = checkpoints/<agent>.npz [changeable
    # at run time]
    checkpoint_out: ''
    # write the checkpoint when the node stops [changeable at run time]
    save_on_exit: true
    # learn from experience (off: greedy evaluation) [changeable at run time]
    learn: true
    # readers the Decision topic must have before the keeper joins (simulator + recorder: 2); the
    # Experience topic needs one fewer [read-only]
    min_subscribers: 1
    # give up (exit 1) after this long without a state from the simulator or, before joining,
    # without the readers it needs; 0 = wait forever. Waiting is logged. [read-only]
    simulator_timeout_s: 600.0
    # write the checkpoint every N finished episodes, off the decision path (0: only at exit)
    # [read-only]
    checkpoint_every: 50
    # after SIGINT/SIGTERM, exit even if flushing, saving or rclpy shutdown is not done
    # [read-only]
    shutdown_timeout_s: 45.0
    # start even though checkpoint_out exists (an earlier result, replaced at the first save);
    # without it that is refused, unless it is the --checkpoint started from (continuing)
    # [read-only]
    force: false
