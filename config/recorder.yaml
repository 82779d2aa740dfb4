# The recorder node: its ROS parameters with their defaults (written by
# scripts/write_param_files.py).
# Use: ros2 run keepaway recorder --ros-args --params-file $(ros2 pkg prefix
# keepaway)/share/keepaway/config/recorder.yaml
# An explicit command-line flag wins over a value from this file.
/keepaway_recorder:
  ros__parameters:
    # bag directory, or X.mcap (metadata.yaml beside it); "" = bags/keepaway_<UTC time> (the
    # parameter says which) [read-only]
    output: ''
    # exact topics to record; () = every /keepaway topic and /clock (space-separated; "" = none)
    # [read-only]
    topics: ''
    # task whose standard topics are subscribed before they are discovered [read-only]
    task: 3v2
    # uncompressed bytes per chunk [read-only]
    chunk_size: 524288
    # zstd or none [read-only]
    compression: zstd
    # how often to look for new topics [changeable at run time]
    discover_every_s: 0.5
    # after SIGINT/SIGTERM, keep recording up to this long while publishers of the recorded topics
    # are still there (they may be flushing their last messages); 0: stop at once [read-only]
    drain_timeout_s: 15.0
