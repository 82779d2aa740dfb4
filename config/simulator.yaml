# The simulator node: its ROS parameters with their defaults (written by
# scripts/write_param_files.py).
# Use: ros2 run keepaway simulator --ros-args --params-file $(ros2 pkg prefix
# keepaway)/share/keepaway/config/simulator.yaml
# An explicit command-line flag wins over a value from this file.
/keepaway_simulator:
  ros__parameters:
    # NvM task name [read-only]
    task: 3v2
    # side of the square region (m) [read-only]
    region_size_m: 20.0
    # physics preset: v9 (the paper's era) or server19 (keepaway_sim.params.PHYSICS_PRESETS)
    # [read-only]
    physics: v9
    # game seed: same seed, same episodes [read-only]
    seed: 0
    # lockstep or realtime [read-only]
    mode: lockstep
    # stop after this many episodes (0: no limit) [read-only]
    episodes: 0
    # stop after this many simulated hours (0: no limit) [read-only]
    hours: 0.0
    # simulator noise [read-only]
    noise: true
    # lockstep: longest wait for a due decision of a keeper that is not alive (its decision
    # writer's DDS liveliness lost: killed, or gone); then HoldBall, counted [changeable at run
    # time]
    decision_timeout_s: 1.0
    # lockstep: longest wait for a due decision of a keeper that is alive (e.g. starved of CPU)
    # but silent; then HoldBall, counted (0: wait as long as it is alive) [read-only]
    silent_timeout_s: 60.0
    # lockstep: wait for a keeper that missed its previous decision and is still not alive (0:
    # default it at once; a rejoining keeper is alive again, so it is waited for) [changeable at
    # run time]
    absent_timeout_s: 0.0
    # realtime: wall time per cycle [changeable at run time]
    cycle_ms: 100.0
    # publish the field markers every so many cycles (0: never) [changeable at run time]
    field_every: 10
    # at start, wait up to this long for every keeper and reader to be matched, then exit 1
    # without starting (0: wait forever) [read-only]
    wait_keepers_s: 600.0
    # readers each state topic must have before the run starts (keeper + recorder: 2); the other
    # topics need one fewer [read-only]
    min_subscribers: 1
    # start only once a recorder said it matched every topic it was asked to record (its latched
    # message on /keepaway_recorder/ready); bringup --record sets it [read-only]
    wait_recorder: false
    # at the end, wait up to this long for every reader (keepers, recorder) to acknowledge
    # everything published before exiting; then warn (what is unacknowledged may be lost)
    # [read-only]
    flush_timeout_s: 60.0
    # print one JSON line per episode and a JSON summary at the end [read-only]
    json: false
