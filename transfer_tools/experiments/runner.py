"""Runs a scenario's (arm, trial) jobs on a local process pool or Ray, resumably, then analyses.

A finished job is on disk (trials/<arm>/trial_<i>.csv + .json, written atomically by the driver
as results arrive); a rerun with the same --out skips them. Jobs are deterministic given the
scenario seed, so a resumed run equals an uninterrupted one.
"""

from __future__ import annotations

import dataclasses
import json
import multiprocessing
import time
from concurrent.futures import FIRST_COMPLETED, ProcessPoolExecutor, wait
from dataclasses import dataclass
from pathlib import Path
from typing import Any, Callable, Iterator

import yaml

from keepaway_sim.outputs import child, safe_name

from transfer_tools.experiments.analysis import summarize
from transfer_tools.experiments.config import Scenario, to_dict
from transfer_tools.experiments.files import atomic_write, is_finished, json_safe, write_trial
from transfer_tools.experiments.plots import plot_run, write_tables
from transfer_tools.experiments.trials import TrialResult, run_trial

RAY_HINT = "pip install -r requirements-ray.txt"


@dataclass
class RunOutcome:
    """What a call to `run` did."""

    out: Path
    ran: int
    skipped: int
    remaining: int
    summary: dict[str, Any] | None


ANALYSIS_FIELDS = ("description", "trials", "block_hours", "threshold_s", "alpha", "comparisons",
                   "claims")
"""Scenario fields that change only how finished trials are read (or how many are run), not
what a trial plays: an --out may be continued and re-summarised with new values of these."""


def prepare_out(sc: Scenario, out: Path, quick: bool) -> None:
    """Save the resolved config; refuse an --out holding results of other trial settings."""
    resolved = json.loads(json.dumps({"quick": quick, **to_dict(sc)}))
    path = out / "config.yaml"
    if path.exists():
        old = yaml.safe_load(path.read_text())
        differ = sorted(k for k in set(old) | set(resolved) if old.get(k) != resolved.get(k))
        played = [k for k in differ if k not in ANALYSIS_FIELDS]
        if played:
            raise ValueError(f"{out}: holds results of a different config ({', '.join(played)} "
                             f"differ; see {path}); use another --out or delete it")
        if not differ:
            return
    atomic_write(path, yaml.safe_dump(resolved, sort_keys=False))


def _pool_results(sc: Scenario, jobs: list[tuple[str, int]], workers: int
                  ) -> Iterator[TrialResult]:
    if workers <= 1:
        for arm, trial in jobs:
            yield run_trial(sc, arm, trial)
        return
    ctx = multiprocessing.get_context("spawn")
    with ProcessPoolExecutor(max_workers=workers, mp_context=ctx) as pool:
        pending = {pool.submit(run_trial, sc, arm, trial) for arm, trial in jobs}
        try:
            while pending:
                done, pending = wait(pending, return_when=FIRST_COMPLETED)
                for f in done:
                    yield f.result()
        finally:
            for f in pending:
                f.cancel()


def require_ray():
    """The ray module (imported lazily: Ray is an optional extra)."""
    try:
        import ray
    except ImportError:
        raise ValueError(f"--ray needs the optional Ray extra: {RAY_HINT}") from None
    return ray


def _ray_results(sc: Scenario, jobs: list[tuple[str, int]], address: str, workers: int
                 ) -> Iterator[TrialResult]:
    ray = require_ray()
    started = False
    if not ray.is_initialized():
        if address == "local":
            ray.init(num_cpus=max(workers, 1), include_dashboard=False,
                     log_to_driver=False)
        else:
            ray.init(address=address, include_dashboard=False, log_to_driver=False)
        started = True
    try:
        remote = ray.remote(num_cpus=1)(run_trial)
        pending = [remote.remote(sc, arm, trial) for arm, trial in jobs]
        while pending:
            done, pending = ray.wait(pending, num_returns=1)
            for ref in done:
                yield ray.get(ref)
    finally:
        if started:
            ray.shutdown()


def complete_trials(sc: Scenario, out: Path) -> int:
    """How many leading trials are finished for every arm."""
    k = 0
    while k < sc.trials and all(is_finished(out, a.name, k) for a in sc.arms):
        k += 1
    return k


def finish(sc: Scenario, out: Path, quick: bool, partial: bool = False) -> dict[str, Any]:
    """Summary JSON/CSV, curve and test tables and the figure of a complete run (or, with
    `partial`, of its leading trials finished for every arm, marked as such)."""
    planned = sc.trials
    if partial:
        done = complete_trials(sc, out)
        if done < 2:
            raise ValueError(f"{out}: {done} trial(s) finished for every arm; a partial "
                             f"summary needs 2")
        sc = dataclasses.replace(sc, trials=done)
    summary, blocks = summarize(sc, out, quick)
    summary["trials_planned"] = planned
    summary["partial"] = sc.trials < planned
    walls = []
    for arm in sc.arms:
        for i in range(sc.trials):
            meta = json.loads(child(out, "trials", arm.name, f"trial_{i:03d}.json").read_text())
            walls.append(meta["info"].get("wall_s", 0.0))
    summary["trial_wall_s_total"] = round(sum(walls), 1)
    summary = json_safe(summary)
    atomic_write(out / "summary.json", json.dumps(summary, indent=2, allow_nan=False) + "\n")
    write_tables(sc, blocks, out)
    tag = f"PARTIAL: {sc.trials} of {planned} trials" if summary["partial"] else ""
    plot_run(sc, blocks, child(out, safe_name(f"{sc.name}.png", "name")), quick, tag)
    return summary


def run(sc: Scenario, out: str | Path, quick: bool = False, workers: int = 1,
        ray_address: str | None = None, limit: int | None = None,
        progress: bool = True, partial: bool = False,
        on_result: Callable[[TrialResult], None] | None = None) -> RunOutcome:
    """Run the unfinished jobs (at most `limit`), then summarise if every job is done (or,
    with `partial`, the leading trials finished for every arm)."""
    out = Path(out)
    if ray_address:
        require_ray()
    prepare_out(sc, out, quick)
    jobs = [(arm.name, i) for i in range(sc.trials) for arm in sc.arms]
    todo = [j for j in jobs if not is_finished(out, *j)]
    skipped = len(jobs) - len(todo)
    if limit is not None:
        todo = todo[:max(limit, 0)]
    bar = None
    if progress and todo:
        from tqdm import tqdm
        bar = tqdm(total=len(jobs), initial=skipped, desc=sc.name, unit="trial")
    t0 = time.perf_counter()
    ran = 0
    results = (_ray_results(sc, todo, ray_address, workers) if ray_address
               else _pool_results(sc, todo, workers))
    try:
        for r in results:
            write_trial(out, r)
            ran += 1
            if on_result is not None:
                on_result(r)
            if bar is not None:
                bar.set_postfix(last=f"{r.arm}#{r.trial}", refresh=False)
                bar.update(1)
    finally:
        if bar is not None:
            bar.close()
    remaining = sum(not is_finished(out, *j) for j in jobs)
    summary = None
    if remaining == 0 or partial:
        summary = finish(sc, out, quick, partial=remaining > 0)
    log = {"ran": ran, "skipped": skipped, "remaining": remaining, "workers": workers,
           "backend": f"ray:{ray_address}" if ray_address else "pool",
           "wall_s": round(time.perf_counter() - t0, 1), "finished_utc": time.strftime(
               "%Y-%m-%dT%H:%M:%SZ", time.gmtime())}
    with (out / "run_log.jsonl").open("a") as f:
        f.write(json.dumps(log) + "\n")
    return RunOutcome(out, ran, skipped, remaining, summary)
