# The replay node (set bag): its ROS parameters with their defaults (written by
# scripts/write_param_files.py).
# Use: ros2 run keepaway replay --ros-args --params-file $(ros2 pkg prefix
# keepaway)/share/keepaway/config/replay.yaml
# An explicit command-line flag wins over a value from this file.
/keepaway_replay:
  ros__parameters:
    # the bag to replay (bag directory or .mcap; required) [read-only]
    bag: ''
    # only these topics (/clock among them to keep simulated time); () = all (space-separated; ""
    # = none) [read-only]
    topics: ''
    # times the recorded (simulated) pace [changeable at run time]
    rate: 1.0
    # as fast as the subscribers take it (true: rate is ignored) [changeable at run time]
    fast: false
    # first simulated time, s (0: from the start) [read-only]
    start_s: 0.0
    # last simulated time, s (0: to the end) [read-only]
    end_s: 0.0
    # first and last episode (inclusive) (FIRST:LAST; "" = all) [read-only]
    episodes: ''
    # start again at the end, until interrupted [changeable at run time]
    loop: false
    # wait until every replayed topic has this many subscribers [read-only]
    wait_subscribers: 0
    # give up waiting for subscribers after this long (then replay anyway) [read-only]
    wait_timeout_s: 30.0
    # seconds between progress lines (0: none) [changeable at run time]
    progress_every_s: 2.0
