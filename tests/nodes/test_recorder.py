"""The recorder's bags: readable by `mcap` and by the independent `rosbags`, complete, with QoS
metadata; a bag cut short by SIGKILL is salvaged by the project's recovery tool."""
import re
import signal
import subprocess
import sys
import time
from pathlib import Path

import pytest
from mcap.reader import make_reader
from mcap_ros2.decoder import DecoderFactory
from rosbags.highlevel import AnyReader

from node_procs import RECORDER
from transfer_tools.bag import BagError, BagReader

pytestmark = pytest.mark.ros

AGENTS = ["keeper_0", "keeper_1", "keeper_2"]
EXPECTED = {
    "/clock": "rosgraph_msgs/msg/Clock",
    "/keepaway/episodes": "keepaway_msgs/msg/EpisodeSummary",
    "/keepaway/field": "visualization_msgs/msg/MarkerArray",
    **{f"/keepaway/{a}/state": "keepaway_msgs/msg/AgentState" for a in AGENTS},
    **{f"/keepaway/{a}/decision": "keepaway_msgs/msg/Decision" for a in AGENTS},
    **{f"/keepaway/{a}/experience": "keepaway_msgs/msg/Experience" for a in AGENTS},
}


def record_run(procs, bag: Path, seed: int, episodes: int, *recorder_args: str):
    # the module's keepers outlive the recorder: no waiting for their publishers to go
    recorder = procs.start("recorder", RECORDER, "--output", str(bag), "--drain-timeout", "1",
                           *recorder_args)
    end = procs.sim("--seed", str(seed), "--episodes", str(episodes),
                    "--min-subscribers", "2").result(240)
    return recorder, end


def test_bag_opens_with_mcap_and_rosbags(procs, policy_keepers, tmp_path):
    bag = tmp_path / "run.mcap"
    recorder, end = record_run(procs, bag, seed=5, episodes=8)
    recorder.send_signal(signal.SIGTERM)  # (bringup stops it with SIGINT)
    assert recorder.wait(30) == 0, procs.log(recorder)
    cycles, episodes = end["total_cycles"], end["episodes"]

    with open(bag, "rb") as f:
        reader = make_reader(f, decoder_factories=[DecoderFactory()])
        assert reader.get_header().profile == "ros2"
        summary = reader.get_summary()
        channels = {c.topic: c for c in summary.channels.values()}
        counts = {summary.channels[i].topic: n
                  for i, n in summary.statistics.channel_message_counts.items()}
        assert {t: summary.schemas[c.schema_id].name for t, c in channels.items()} == EXPECTED
        for c in channels.values():
            assert c.message_encoding == "cdr"
            assert summary.schemas[c.schema_id].encoding == "ros2msg"
            assert "reliability: reliable" in c.metadata["offered_qos_profiles"]
        seen = [(m.episode, m.cycle) for _, _, _, m in
                reader.iter_decoded_messages(topics=["/keepaway/keeper_0/state"])]
    # one state per agent per cycle, plus each episode's terminal state; none lost, none twice
    for a in AGENTS:
        assert counts[f"/keepaway/{a}/state"] == cycles + episodes
    assert len(set(seen)) == len(seen) == cycles + episodes
    # /clock: one per batch of states (an episode's end has its own cycle of simulated time)
    assert counts["/clock"] == cycles + episodes and counts["/keepaway/episodes"] == episodes

    assert (tmp_path / "metadata.yaml").is_file()  # the run folder is a rosbag2 bag directory
    with AnyReader([tmp_path]) as reader:
        by_topic = {c.topic: c for c in reader.connections}
        assert {t: c.msgtype for t, c in by_topic.items()} == EXPECTED
        assert by_topic["/keepaway/keeper_1/state"].msgcount == cycles + episodes
        summaries = [reader.deserialize(raw, conn.msgtype) for conn, _, raw in
                     reader.messages(connections=[by_topic["/keepaway/episodes"]])]
    assert [s.duration_cycles for s in summaries] == end["durations"]


def test_sigkilled_recorder_bag_is_recovered(procs, policy_keepers, tmp_path):
    bag = tmp_path / "killed.mcap"
    recorder, end = record_run(procs, bag, 6, 10, "--chunk-size", "16384")
    time.sleep(2.0)  # let the recorder take what it was sent
    recorder.kill()
    recorder.wait()
    with pytest.raises(BagError):
        BagReader(bag).topics  # an unfinished file: strict readers refuse it
    out = tmp_path / "recovered.mcap"
    result = subprocess.run([sys.executable, "-m", "transfer_tools.cli.recover", str(bag), "-o",
                             str(out)], capture_output=True, text=True, timeout=120)
    assert result.returncode == 0, result.stderr
    recovered = int(re.search(r"recovered (\d+) messages", result.stdout).group(1))
    assert recovered > 0
    topics = BagReader(out).topics
    assert sum(t.message_count for t in topics.values()) == recovered
    states = topics["/keepaway/keeper_0/state"].message_count
    assert 0 < states <= end["total_cycles"] + end["episodes"]
    with AnyReader([out]) as reader:
        assert sum(c.msgcount for c in reader.connections) == recovered


def test_recorder_on_a_full_disk_exits_with_an_error_and_a_readable_bag(procs, policy_keepers,
                                                                        tmp_path):
    import resource
    import yaml
    limit = 48 * 1024

    def small_files():  # a full disk, as the recorder sees it: writes fail with EFBIG
        resource.setrlimit(resource.RLIMIT_FSIZE, (limit, limit))

    run = tmp_path / "run"
    run.mkdir()
    err = tmp_path / "full.err"
    with open(err, "wb") as log:
        recorder = subprocess.Popen([sys.executable, "-m", RECORDER, "--output",
                                     str(run / "run.mcap"), "--chunk-size", "8192"],
                                    stdout=log, stderr=log, preexec_fn=small_files)
    procs.children.append(recorder)
    procs.sim("--seed", "7", "--episodes", "12", "--min-subscribers", "2").result(240)
    if recorder.poll() is None:
        recorder.send_signal(signal.SIGINT)
    assert recorder.wait(60) == 1, err.read_text()
    # (Fast DDS also complains: the limit applies to its shared-memory files too)
    errors = [line for line in err.read_text().splitlines() if line.startswith("recorder:")]
    assert len(errors) == 1 and errors[0].startswith("recorder: error: "), errors
    assert "file size limit reached" in errors[0] and "Traceback" not in err.read_text()
    kept = int(re.search(r"finished with the (\d+) messages", errors[0]).group(1))
    assert kept > 0 and BagReader(run).message_count == kept
    info = yaml.safe_load((run / "metadata.yaml").read_text())["rosbag2_bagfile_information"]
    assert info["message_count"] == kept
    assert sorted(p.name for p in run.iterdir()) == ["metadata.yaml", "run.mcap"]


def wait_for(condition, timeout_s: float, what: str) -> None:
    deadline = time.monotonic() + timeout_s
    while not condition():
        assert time.monotonic() < deadline, f"timed out waiting for {what}"
        time.sleep(0.05)


def test_a_run_starts_only_once_the_recorder_matched_every_topic_it_records(
        procs, policy_keepers, ros_node, tmp_path):
    """Not only the task's standard topics: one the recorder can subscribe to only once it is
    published (its type unknown before) holds the run until it is matched (issue 13)."""
    from std_msgs.msg import String
    bag = tmp_path / "extra.mcap"
    extra = "/test_extra/chatter"
    recorder = procs.start("recorder", RECORDER, "--output", str(bag), "--drain-timeout", "1",
                           "--topics", "/keepaway/episodes", "/keepaway/keeper_0/state", extra)
    sim = procs.sim("--seed", "3", "--episodes", "2", "--wait-recorder")
    wait_for(lambda: "the recorder: not ready" in procs.log(sim.proc), 240,
             "the simulator to say it waits for the recorder")
    wait_for(lambda: f"{extra}: not published yet" in procs.log(recorder), 240,
             "the recorder to name the topic it lacks")
    assert not sim.episodes and sim.proc.poll() is None  # still waiting, nothing played
    published = time.time_ns()  # the recorder's receive stamps use the same (system) clock
    pub = ros_node.create_publisher(String, extra, 10)
    n = 0
    while sim.proc.poll() is None:  # chatter until the run has ended
        pub.publish(String(data=str(n)))
        n += 1
        time.sleep(0.1)
    end = sim.result(60)
    recorder.send_signal(signal.SIGINT)
    assert recorder.wait(60) == 0, procs.log(recorder)
    assert "ready: every one of the 3 topics asked for is matched" in procs.log(recorder)
    reader = BagReader(bag)
    assert reader.topics["/keepaway/episodes"].message_count == end["episodes"] == 2
    assert reader.topics["/keepaway/keeper_0/state"].message_count == \
        end["total_cycles"] + end["episodes"]  # every state: the run waited for the recorder
    assert reader.topics[extra].message_count > 0
    states = [m.log_time_ns for m in reader.messages(decode=False)
              if m.topic == "/keepaway/keeper_0/state"]
    assert min(states) > published  # the game started after the extra topic appeared
