"""Bad-value and clobber tables of every CLI, shared by the tests (in-process) and by
benchmarks/reliability_probe.py (subprocesses, which also classify hangs and tracebacks).

A case is (cli, argv, needle): argv may hold {placeholders} filled from `fixtures()`; the run
must exit non-zero with exactly one stderr line containing `needle` (what was wrong), and
create no file at {out} / {outdir}.
"""
from __future__ import annotations

import importlib
import io
import json
import re
import sys
from contextlib import redirect_stderr, redirect_stdout
from dataclasses import dataclass
from pathlib import Path

MAINS = {
    "train": "keeper_agents.cli.train:main",
    "transfer": "transfer_tools.cli.transfer:main",
    "collect": "transfer_tools.cli.collect:main",
    "recover": "transfer_tools.cli.recover:main",
    "render": "keepaway_sim.cli.render:main",
    "sim_benchmark": "keepaway_sim.cli.benchmark:main",
    "experiment": "transfer_tools.experiments.cli:main",
    "offline_keeper": "keeper_agents.ros.offline_keeper:main",
    "plot": "keeper_agents.cli.plot:main",
    # refused before anything starts (were a check gone, a one-episode run would start)
    "bringup": "keepaway_sim.ros.bringup:main",
    # the keeper node's start-up checks (what its main and bringup run before any ROS)
    "keeper": "cli_tables:keeper_start_checks",
}


def keeper_start_checks(argv: list[str]) -> int:
    """The keeper's checks of its command line at start (exit 2 with one line if refused)."""
    from keeper_agents.ros import keeper_node
    keeper_node.parse_args(list(argv))
    return 0


@dataclass(frozen=True)
class Case:
    """One hostile invocation and what its error line must name."""

    cli: str
    argv: tuple[str, ...]
    needle: str

    @property
    def id(self) -> str:
        return f"{self.cli} {' '.join(self.argv)}"[:90]


def _cases(cli: str, base: list[str], rows: list[tuple[list[str], str]]) -> list[Case]:
    return [Case(cli, tuple(base + argv), needle) for argv, needle in rows]


NUMBER_BAD = ["nan", "inf", "-inf", "-1", "abc"]
"""what every numeric option is tried with (plus its own out-of-range values)"""


def _numeric(option: str, extra: tuple[str, ...] = (), skip: tuple[str, ...] = ()):
    return [([option, v], option) for v in [*NUMBER_BAD, *extra] if v not in skip]


TRAIN = ["--hours", "0.001", "-q", "--param", "table_size=4096", "--out", "{outdir}"]
TRANSFER = ["--method", "policy_to_value", "--bag", "{bag}", "--target", "rbf", "--quiet",
            "--out", "{out}"]
COLLECT = ["--policy", "hand_coded", "--tuples", "20", "--out", "{out}"]
RENDER = ["--max-cycles", "5", "--no-gif", "--out-dir", "{outdir}"]
OFFLINE = ["--out", "{out}"]
PLOT = ["{run}/curve.csv", "--out", "{outdir}/curves.png"]
BRINGUP = ["--episodes", "1", "--out", "{outdir}"]

BAD_VALUES: list[Case] = [
    # train -------------------------------------------------------------------------------------
    *_cases("train", TRAIN, [
        *_numeric("--hours", ("0",)), *_numeric("--seed", ("1.5",)),
        *_numeric("--region-size", ("5", "100")), *_numeric("--checkpoint-every"),
        *_numeric("--max-wall-minutes", skip=("-1",)), (["--max-wall-minutes", "-1"], "-1"),
        (["--task", "100v2"], "--task"), (["--task", "3x2"], "--task"),
        (["--task", "1v1"], "--task"), (["--representation", "bogus"], "bogus"),
        (["--physics", "v8"], "physics"), (["--population-parallel"], "population_parallel"),
        (["--param", "alpha=.nan"], "alpha"), (["--param", "alpha=.inf"], "alpha"),
        (["--param", "alpha=-1"], "alpha"), (["--param", "alpha=x"], "alpha"),
        (["--param", "alpha=[1]"], "alpha"), (["--param", "n_tilings=2.5"], "n_tilings"),
        (["--param", "bogus=1"], "bogus"), (["--param", "alpha"], "--param"),
        (["--params-file", "{missing}"], "--params-file"),
        (["--params-file", "{dir}"], "--params-file"),
        (["--params-file", "{bad_yaml}"], "--params-file"),
        (["--params-file", "{list_yaml}"], "--params-file"),
        (["--params-file", "{nan_yaml}"], "alpha"),
        (["--init-from", "{missing}"], "--init-from"), (["--init-from", "{file}"], "--init-from"),
        (["--init-from", "{dir}"], "keeper_0.npz"),
    ]),
    # transfer ----------------------------------------------------------------------------------
    *_cases("transfer", TRANSFER, [
        (["--target-params", '{"alpha": NaN}'], "alpha"),
        (["--target-params", '{"alpha": Infinity}'], "alpha"),
        (["--target-params", '{"alpha": -Infinity}'], "alpha"),
        (["--target-params", '{"alpha": -1}'], "alpha"),
        (["--target-params", '{"alpha": "x"}'], "alpha"),
        (["--target-params", '{"sigma": 0}'], "sigma"),
        (["--target-params", '{"tile_widths": [1, 2]}'], "tile_widths"),
        (["--target-params", "not json"], "--target-params"),
        (["--target-params", "[1]"], "--target-params"),
        (["--params", '{"passes": 0}'], "passes"), (["--params", '{"passes": -4}'], "passes"),
        (["--params", '{"passes": NaN}'], "passes"), (["--params", '{"passes": "5"}'], "passes"),
        (["--params", '{"passes": 1.5}'], "passes"),
        (["--params", '{"holdout": 2}'], "holdout"), (["--params", '{"holdout": -0.1}'],
                                                      "holdout"),
        (["--params", '{"holdout": 1}'], "holdout"), (["--params", '{"seed": -1}'], "seed"),
        (["--params", '{"bogus": 1}'], "bogus"),
        *_numeric("--region-size"), *_numeric("--last", ("0", "2.5")),
        *_numeric("--seed", ("1.5", "4294967296")),
        (["--episodes", "3"], "--episodes"), (["--episodes", "a:b"], "--episodes"),
        (["--episodes", "5:2"], "--episodes"), (["--episodes", "-3:"], "--episodes"),
        (["--target-task", "100v2"], "--target-task"),
        (["--source", "{missing}.npz"], "--source"), (["--source", "{garbage}"], "garbage"),
        (["--bag", "{missing}"], "missing"), (["--bag", "{file}"], "plain.txt"),
        (["--bag", "{nan_bag}"], "NaN"), (["--bag", "{bad_action_bag}"], "action 7"),
        (["--method", "bogus"], "bogus"), (["--target", "bogus"], "bogus"),
        (["--target-params", '{"epsilon": 2}', "--target", "nn"], "epsilon"),
        (["--target-params", '{"pop_size": 0}', "--target", "neat", "--method",
          "value_to_policy"], "pop_size"),
    ]),
    # collect -----------------------------------------------------------------------------------
    *_cases("collect", COLLECT, [
        (["--agent", "keeper_9"], "keeper_9"), (["--agent", "taker_0"], "taker_0"),
        *_numeric("--tuples", ("0", "2.5")), *_numeric("--seed"), *_numeric("--region-size"),
        (["--task", "100v2"], "--task"), (["--task", "3v"], "--task"),
        (["--policy", "bogus"], "--policy"), (["--physics", "v8"], "physics"),
    ]),
    *_cases("collect", ["--tuples", "20", "--out", "{out}"], [
        (["--checkpoint", "{missing}"], "missing"),
        (["--checkpoint", "{dir}"], "adir"),
        (["--checkpoint", "{garbage}"], "garbage"),
        (["--checkpoint", "{ckpt}", "--task", "4v3"], "4v3"),
        (["--checkpoint", "{ckpt}", "--checkpoint", "{ckpt}"], "--checkpoint"),
        (["--checkpoint", "{relabelled}"], "altered"),
        (["--checkpoint", "{retasked}"], "altered"),
        (["--checkpoint", "{list_header}"], "header"),
        (["--checkpoint", "{string_task}"], "task"),
    ]),
    # recover -----------------------------------------------------------------------------------
    *_cases("recover", [], [
        (["{missing}", "-o", "{out}"], "missing"), (["{file}", "-o", "{out}"], "plain.txt"),
    ]),
    # render ------------------------------------------------------------------------------------
    *_cases("render", RENDER, [
        (["--task", "100v2"], "--task"), *_numeric("--region"), *_numeric("--seed"),
        *_numeric("--episode", ("1.5",)), *_numeric("--max-cycles", ("0",)),
        *_numeric("--panels", ("0",)), *_numeric("--fps", ("0",)),
        (["--policy", "bogus"], "--policy"), (["{missing}"], "missing"),
        (["--physics", "v8"], "physics"),
    ]),
    Case("render", ("--max-cycles", "5", "--no-gif", "--out-dir", "{file}"), "--out-dir"),
    Case("render", ("--max-cycles", "5", "--out-dir", "{outdir}", "--strip", "{dir}"),
         "--strip"),
    # sim_benchmark -----------------------------------------------------------------------------
    *_cases("sim_benchmark", ["--episodes", "2", "--policy", "random"], [
        (["--task", "100v2"], "--task"), *_numeric("--region"), *_numeric("--seed"),
        *_numeric("--episodes", ("1",)), *_numeric("--throughput-cycles"),
        (["--policy", "bogus"], "--policy"), (["--physics", "v8"], "physics"),
    ]),
    # experiment --------------------------------------------------------------------------------
    *_cases("experiment", ["--out", "{outdir}", "-q", "--workers", "1"], [
        (["{missing}.yaml"], "missing"), (["no_such_scenario"], "no_such_scenario"),
        (["{scenario_passes}"], "passes"), (["{scenario_escape}"], "name"),
        (["{scenario_absolute}"], "name"), (["{scenario_hours}"], "hours"),
        (["{scenario_alpha}"], "alpha"), (["{scenario_trials}"], "trials"),
        (["{scenario_bad_yaml}"], "YAML"),
        (["{scenario}", "--trials", "0"], "--trials"), *[(["{scenario}", *a], n) for a, n in
                                                        _numeric("--seed")],
        *[(["{scenario}", *a], n) for a, n in _numeric("--workers", ("0",))],
        *[(["{scenario}", *a], n) for a, n in _numeric("--champion-episodes", ("1.5",))],
        (["{scenario}", "--limit", "0"], "--limit"),
    ]),
    Case("experiment", ("{scenario}", "--out", "{file}", "-q", "--workers", "1"), "--out"),
    # offline_keeper (argument checks run before any ROS import) -------------------------------
    *_cases("offline_keeper", OFFLINE, [
        (["--method", "bogus"], "bogus"), (["--target", "bogus"], "bogus"),
        (["--target-params", '{"alpha": NaN}'], "alpha"),
        (["--params", '{"passes": -4}'], "passes"),
        *_numeric("--idle-timeout"), *_numeric("--end-grace"), *_numeric("--seed"),
        *_numeric("--last", ("0",)), *_numeric("--region-size"),
        (["--agent", "keeper_x"], "keeper_x"), (["--episodes", "x"], "--episodes"),
        (["--method", "complexify", "--target", "cmac2d"], "--source"),
    ]),
    # plot --------------------------------------------------------------------------------------
    *_cases("plot", PLOT, [
        *_numeric("--block-hours", ("0",)), (["--baseline", "x=nan"], "--baseline x"),
        (["--baseline", "x"], "--baseline"), (["--baseline", "x=abc"], "--baseline x"),
    ]),
    Case("plot", ("{missing}.csv", "--out", "{outdir}/curves.png"), "missing"),
    # bringup (every child's command line checked by the child's own parser) ------------------
    *_cases("bringup", BRINGUP, [
        *_numeric("--region-size", ("0",)), (["--region-size", "5"], "region_size"),
        *_numeric("--decision-timeout", ("0",)),
        *_numeric("--seed", ("1.5", "4294967296")), *_numeric("--hours", skip=("-1",)),
        (["--hours", "-1"], "--hours"), *_numeric("--episodes", ("1.5",)),
        *_numeric("--restarts"), *_numeric("--progress-every", ("0",)),
        *[(a, "silent") for a, _ in _numeric("--silent-timeout")],
        *_numeric("--checkpoint-every", skip=("-1", "nan", "inf", "-inf")),
        (["--checkpoint-every", "-1"], "checkpoint_every"),
        (["--task", "100v2"], "100v2"), (["--task", "3x2"], "3x2"),
        (["-r", "nonsense"], "nonsense"), (["--params", '{"alpha": NaN}'], "alpha"),
        (["--params", '{"alpha": -1}'], "alpha"), (["--params", "[1]"], "JSON object"),
        (["--params", '{"bogus": 1}'], "bogus"), (["--policy", "bogus"], "bogus"),
        (["--mode", "fast"], "--mode"),
    ]),
    Case("bringup", ("--out", "{outdir}"), "--episodes"),  # a run without an end
]


# clobber table: (cli, argv, what must survive unchanged); every run must be refused -----------
CLOBBER: list[tuple[str, tuple[str, ...], str]] = [
    ("train", ("--hours", "0.001", "-q", "--out", "{run}"), "{run}/config.json"),
    ("train", ("--hours", "-1", "-q", "--out", "{run}"), "{run}/checkpoints/keeper_0.npz"),
    ("train", ("--hours", "0.001", "-q", "--init-from", "{run}/checkpoints", "--out", "{run}",
               "--force"), "{run}/checkpoints/keeper_0.npz"),
    ("train", ("--hours", "0.001", "-q", "--out", "{file}"), "{file}"),
    ("transfer", ("--method", "policy_to_value", "--bag", "{bag}", "--target", "rbf", "--out",
                  "{bag}", "--force", "--quiet"), "{bag}"),
    ("transfer", ("--method", "policy_to_value", "--bag", "{bag}", "--target", "rbf", "--out",
                  "{ckpt}", "--quiet"), "{ckpt}"),
    ("transfer", ("--method", "complexify", "--source", "{ckpt}", "--target", "cmac2d",
                  "--out", "{ckpt}", "--force", "--quiet"), "{ckpt}"),
    ("collect", ("--checkpoint", "{ckpt}", "--tuples", "20", "--out", "{ckpt}", "--force"),
     "{ckpt}"),
    ("collect", ("--policy", "hand_coded", "--tuples", "20", "--out", "{bag}"), "{bag}"),
    ("recover", ("{bag}", "-o", "{bag}", "--force"), "{bag}"),
    ("recover", ("{bag}", "-o", "{file}"), "{file}"),
    ("render", ("--max-cycles", "5", "--no-gif", "--strip", "{png}"), "{png}"),
    ("render", ("--max-cycles", "5", "--gif", "{png}", "--strip", "{png}", "--force"), "{png}"),
    ("render", ("{bag}", "--no-gif", "--strip", "{bag}", "--force"), "{bag}"),
    ("offline_keeper", ("--out", "{ckpt}"), "{ckpt}"),
    ("offline_keeper", ("--method", "complexify", "--target", "cmac2d", "--source", "{ckpt}",
                        "--out", "{ckpt}", "--force"), "{ckpt}"),
    ("experiment", ("{scenario}", "--out", "{scenario_dir}", "-q", "--workers", "1"),
     "{scenario}"),
    ("experiment", ("{scenario}", "--out", "{bringup_run}", "-q", "--workers", "1"),
     "{bringup_run}"),  # a folder of other results is no experiment to continue
    ("plot", ("{run}/curve.csv", "--out", "{run}/curve.csv", "--force"), "{run}/curve.csv"),
    ("plot", ("{run}/curve.csv", "--out", "{png}"), "{png}"),
    # bringup: --episodes 1 so that, were the check gone, the run would end (and be caught)
    ("bringup", ("--episodes", "1", "--out", "{bringup_run}"), "{bringup_run}"),
    ("bringup", ("--episodes", "1", "--record", "--out", "{bringup_run}"), "{bringup_run}"),
    ("bringup", ("--episodes", "1", "--record", "{bag}", "--out", "{outdir}"), "{bag}"),
    ("keeper", ("--checkpoint-out", "{ckpt}"), "{ckpt}"),
    ("keeper", ("--checkpoint-out", "{ckpt}", "--checkpoint", "{garbage}"), "{ckpt}"),
]

SCENARIO = {"name": "tiny", "trials": 1, "comparisons": [],
            "arms": [{"name": "base", "target": {"representation": "cmac", "hours": 0.001,
                                                 "params": {"table_size": 4096}}}]}
TRANSFER_ARM = {"name": "t", "source": {"representation": "cmac", "hours": 0.001},
                "collect": {"tuples": 10}, "method": "value_to_value",
                "method_params": {"passes": 1},
                "target": {"representation": "rbf", "hours": 0.001}}


def _scenario(tmp: Path, file_stem: str, **changes) -> str:
    sc = json.loads(json.dumps(SCENARIO))
    for key, value in changes.items():
        if key == "arm":
            sc["arms"].append(value)
        else:
            sc[key] = value
    path = tmp / f"{file_stem}.yaml"
    path.write_text(json.dumps(sc))  # JSON is YAML; NaN/Infinity become .nan/.inf below
    path.write_text(path.read_text().replace("NaN", ".nan").replace("Infinity", ".inf"))
    return str(path)


def _altered_checkpoint(src: Path, dst: Path, change) -> str:
    import numpy as np
    with np.load(src) as z:
        arrays = {k: z[k] for k in z.files}
    meta = json.loads(arrays.pop("__meta__").tobytes())
    meta = change(meta)
    np.savez(dst, __meta__=np.frombuffer(json.dumps(meta).encode(), np.uint8), **arrays)
    return str(dst)


def fixtures(tmp: Path) -> dict[str, str]:
    """Inputs of the tables under `tmp`: a checkpoint, an experience bag, a trained run, ..."""
    from keeper_agents.representations import make_representation
    from keeper_agents.trainer import TrainConfig, train
    from keepaway_sim import TaskConfig
    from transfer_tools.bag import BagWriter
    from transfer_tools.experience.table import (EXPERIENCE_TYPE, experience_topic, to_messages,
                                           write_experience)
    from transfer_tools.experience.collect import FixedPolicy, play

    tmp.mkdir(parents=True, exist_ok=True)
    task = TaskConfig()
    f = {"tmp": str(tmp), "out": str(tmp / "new_out.npz"), "outdir": str(tmp / "new_outdir"),
         "missing": str(tmp / "missing"), "file": str(tmp / "plain.txt"),
         "dir": str(tmp / "adir"), "garbage": str(tmp / "garbage.npz"),
         "png": str(tmp / "old.png")}
    Path(f["file"]).write_text("an unrelated file\n")
    Path(f["dir"]).mkdir(exist_ok=True)
    Path(f["garbage"]).write_bytes(b"not a checkpoint" * 8)
    Path(f["png"]).write_bytes(b"an earlier image")
    (tmp / "bad.yaml").write_text("alpha: [1, 2\n")
    (tmp / "list.yaml").write_text("- 1\n- 2\n")
    (tmp / "nan.yaml").write_text("alpha: .nan\n")
    f.update(bad_yaml=str(tmp / "bad.yaml"), list_yaml=str(tmp / "list.yaml"),
             nan_yaml=str(tmp / "nan.yaml"))

    ckpt = make_representation("cmac", task, {"table_size": 4096}, 1).save(tmp / "cmac.npz")
    f["ckpt"] = str(ckpt)
    f["relabelled"] = _altered_checkpoint(ckpt, tmp / "relabelled.npz",
                                          lambda m: {**m, "name": "rbf"})
    f["retasked"] = _altered_checkpoint(
        ckpt, tmp / "retasked.npz",
        lambda m: {**m, "task": {"n_keepers": 4, "n_takers": 3, "region_size_m": 20.0}})
    f["list_header"] = _altered_checkpoint(ckpt, tmp / "list_header.npz", lambda m: [m])
    f["string_task"] = _altered_checkpoint(ckpt, tmp / "string_task.npz",
                                           lambda m: {**m, "task": "3v2"})

    exp = play(task, [FixedPolicy(task, "hand_coded", 0)], seed=0, rows=30,
               record=True).experience
    write_experience(tmp / "exp.mcap", exp)
    f["bag"] = str(tmp / "exp.mcap")
    for name, change in (("nan_bag", {"state": [float("nan")] * task.n_state_vars}),
                         ("bad_action_bag", {"action": 7})):
        msgs = to_messages(exp)
        first = next(i for i, m in enumerate(msgs) if not m["terminal"])
        msgs[first].update(change)
        with BagWriter(tmp / f"{name}.mcap") as w:
            for m in msgs:
                stamp = m["stamp"]["sec"] * 1_000_000_000 + m["stamp"]["nanosec"]
                w.write(experience_topic(m["agent"]), m, stamp, type_name=EXPERIENCE_TYPE)
        f[name] = str(tmp / f"{name}.mcap")

    train(TrainConfig(hours=0.002, params={"table_size": 4096}), tmp / "run")
    f["run"] = str(tmp / "run")

    f["scenario"] = _scenario(tmp, "tiny")
    f["scenario_passes"] = _scenario(tmp, "passes", arm={**TRANSFER_ARM,
                                                         "method_params": {"passes": -4}})
    f["scenario_escape"] = _scenario(tmp, "escape", name="../../victim")
    f["scenario_absolute"] = _scenario(tmp, "absolute", name=str(tmp / "victim"))
    f["scenario_hours"] = _scenario(tmp, "hours", arms=[{"name": "base", "target": {
        "representation": "cmac", "hours": float("inf")}}])
    f["scenario_alpha"] = _scenario(tmp, "alpha", arms=[{"name": "base", "target": {
        "representation": "cmac", "hours": 0.001, "params": {"alpha": float("nan")}}}])
    f["scenario_trials"] = _scenario(tmp, "trials", trials=-4)
    (tmp / "badyaml.yaml").write_text("name: x\narms: [\n")
    f["scenario_bad_yaml"] = str(tmp / "badyaml.yaml")
    f["scenario_dir"] = str(tmp)
    run = tmp / "bringup_run"  # what `bringup --record --out RUN` leaves
    for name, data in (("run.mcap", Path(f["bag"]).read_bytes()), ("metadata.yaml", b"{}\n"),
                       ("checkpoints/keeper_0.npz", ckpt.read_bytes()),
                       ("logs/simulator.log", b"simulator: 1 episodes\n")):
        (run / name).parent.mkdir(parents=True, exist_ok=True)
        (run / name).write_bytes(data)
    f["bringup_run"] = str(run)
    return f


def fill(argv, f: dict[str, str]) -> list[str]:
    """argv with its {placeholders} replaced (JSON braces left alone)."""
    return [re.sub(r"\{(\w+)\}", lambda m: f.get(m.group(1), m.group(0)), a) for a in argv]


def run_in_process(cli: str, argv: list[str]) -> tuple[int, str]:
    """(exit status, stderr) of one CLI run inside this process (SystemExit included)."""
    module, _, name = MAINS[cli].partition(":")
    main = getattr(importlib.import_module(module), name)
    err, out = io.StringIO(), io.StringIO()
    with redirect_stderr(err), redirect_stdout(out):
        try:
            code = main(list(argv))
        except SystemExit as e:
            code = e.code if isinstance(e.code, int) else 1
    return int(code or 0), err.getvalue()


def error_lines(stderr: str) -> list[str]:
    """The stderr lines that are not progress-bar or warning noise."""
    return [ln for ln in stderr.splitlines() if ln.strip() and "\r" not in ln
            and not ln.lstrip().startswith(("Warning", "warn"))]


if __name__ == "__main__":  # print the table sizes
    print(len(BAD_VALUES), "bad-value cases,", len(CLOBBER), "clobber cases", file=sys.stdout)
