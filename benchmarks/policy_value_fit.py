"""What ORT 2c's offline fit leaves: a policy -> value target against its source, right after transfer.

    .venv/bin/python benchmarks/policy_value_fit.py --trials 3 [--scenario YAML]

docs/results.md ("ORT policy -> value with a 700 h NEAT source") found the rbf keepers started
from a strong NEAT source holding the ball far shorter than the source did, and learning little
on-line. For trials 0.. of a policy -> value scenario (default: paper_scale/
ort_policy_value_paper.yaml) this runs a trial's source training, recording and offline
transfer with the experiment runner's phase functions (transfer_tools.experiments.trials: the
same seeds and calls) and measures, before any on-line learning: the source's greedy hold time
over the recording's episodes; the returns the fit is trained on (decision's return to its
episode's end, in the keepers' reward units); the fit's RMSE; on the recorded decision states,
how often the target's greedy action is the recorded one and its Q gap between that action and
the best other; and the target's own greedy hold time over --episodes episodes (no learning,
games of their own seed). One JSON object per trial goes to --out if given (never overwritten).
`--synthetic` instead fits the same targets built from returns that do not depend on the state
(exponential, a given share of "hold" recorded) and prints how often the fit's greedy action
is "hold": what the fit alone does to the 10 % gap the factor 0.9 leaves.
"""

from __future__ import annotations

import argparse
import json
import platform
import sys
import time
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))

DEFAULT = (Path(__file__).resolve().parents[1] / "transfer_tools" / "experiments" / "scenarios"
           / "paper_scale" / "ort_policy_value_paper.yaml")
EVAL_SEED_PART = 7  # the greedy evaluation's games: derive_seed(trial seed, 7), not a runner seed


def fit_agreement(rep, states: np.ndarray, actions: np.ndarray) -> dict:
    """Share of `states` where `rep`'s greedy action is `actions`, and its Q margins there."""
    q = np.array([rep.q_values(s) for s in states])
    if not np.isfinite(q).all():
        raise ValueError("the target's Q values are not all finite")
    greedy = q.argmax(axis=1)
    chosen = q[np.arange(len(q)), actions]
    others = q.copy()
    others[np.arange(len(q)), actions] = -np.inf
    margin = chosen - others.max(axis=1)  # > 0: the recorded action is the greedy one
    return {"greedy_is_recorded": float(np.mean(greedy == actions)),
            "median_margin": float(np.median(margin)),
            "median_q_recorded": float(np.median(chosen))}


def synthetic_fit(mean_return: float, n: int = 9600, hold_share: float = 0.78,
                  passes: int = 3, factor: float = 0.9, seed: int = 0) -> dict:
    """Fit an rbf to 2c targets of state-independent exponential returns; greedy shares."""
    from keeper_agents.representations import make_representation
    from keepaway_sim import TaskConfig
    from transfer_tools.methods.value_fit import examples_from_q
    task = TaskConfig()
    rng = np.random.default_rng(seed)
    states = np.column_stack([rng.uniform(0.0, 15.0, (n, task.n_state_vars - 2)),
                              rng.uniform(0.0, 90.0, (n, 2))])  # distances (m), angles (deg)
    actions = np.where(rng.random(n) < hold_share, 0, rng.integers(1, task.n_actions, n))
    returns = rng.exponential(mean_return, n)
    q = np.repeat(factor * returns[:, None], task.n_actions, axis=1)
    q[np.arange(n), actions] = returns
    ex = examples_from_q(states, actions, q, np.arange(n))
    rep = make_representation("rbf", task, {}, seed=seed)
    rep.train_toward(ex.states, ex.actions, ex.targets, passes=passes)
    greedy = np.array([rep.q_values(s) for s in states]).argmax(axis=1)
    return {"mean_return": mean_return, "greedy_hold_share": float(np.mean(greedy == 0)),
            "greedy_is_recorded": float(np.mean(greedy == actions)), "hold_share": hold_share}


def run_trial(scenario_path: str, trial: int, episodes: int, quick: bool = False) -> dict:
    """One trial's source, recording and offline transfer (the runner's phases), measured."""
    from transfer_tools.experience.collect import hold_time
    from transfer_tools.experience.table import episode_returns
    from transfer_tools.experiments import trials as T
    from transfer_tools.experiments.config import load
    sc = load(scenario_path, quick=quick)
    arm = next(a for a in sc.arms if a.method == "policy_to_value")
    seed = T.trial_seed(sc.seed, trial)
    sources, _ = T.train_source(arm, seed)
    experience, collect = T.record_tuples(arm, sources, seed)
    targets, info = T.transfer_to_target(arm, sources, experience, seed)
    returns = episode_returns(experience)
    rows = np.flatnonzero(experience.decisions & np.isfinite(returns))
    states, actions = experience.state[rows], experience.action[rows]
    greedy_hold = hold_time(T.learner_task(arm.target), targets, episodes,
                            seed=T.derive_seed(seed, EVAL_SEED_PART))
    return {"scenario": sc.name, "trial": trial,
            "source_greedy_hold_s": float(np.mean(collect.holds)),
            "source_episodes": int(len(collect.holds)),
            "decisions": int(len(rows)),
            "recorded_hold_share": float(np.mean(actions == 0)),
            "return_mean": float(np.mean(returns[rows])),
            "return_sd": float(np.std(returns[rows])),
            "fit_train_rmse": info.get("transfer_train_rmse"),
            "fit": fit_agreement(targets[0], states, actions),
            "target_greedy_hold_s": greedy_hold, "target_episodes": episodes}


def main(argv: list[str] | None = None) -> int:
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--scenario", default=str(DEFAULT), help="a policy -> value scenario YAML")
    p.add_argument("--trials", type=int, default=3)
    p.add_argument("--first", type=int, default=0, help="first trial index")
    p.add_argument("--episodes", type=int, default=200, help="greedy episodes of the target")
    p.add_argument("--quick", action="store_true", help="the scenario's small variant")
    p.add_argument("--out", help="JSON-lines file for the rows (must not exist)")
    p.add_argument("--synthetic", action="store_true",
                   help="fit state-independent returns (3 seeds, 3 and 30 passes) instead")
    args = p.parse_args(argv)
    for name in ("trials", "episodes"):
        if getattr(args, name) < 1:
            p.error(f"--{name}: expected at least 1, got {getattr(args, name)}")
    if args.first < 0:
        p.error(f"--first: expected at least 0, got {args.first}")
    if args.out and Path(args.out).exists():
        p.error(f"--out: {args.out} exists (not overwritten)")
    print(f"{platform.machine()}, Python {platform.python_version()}, "
          f"{time.strftime('%Y-%m-%d %H:%M UTC', time.gmtime())}", flush=True)
    if args.synthetic:  # the fit is linear in its targets: the mean return only scales Q
        for passes in (3, 30):
            for seed in range(3):
                r = synthetic_fit(157.0, passes=passes, seed=seed)
                print(f"passes {passes}, seed {seed}: {r['hold_share']:.0%} hold recorded, "
                      f"greedy hold on {r['greedy_hold_share']:.1%}, greedy = recorded on "
                      f"{r['greedy_is_recorded']:.1%} of the states", flush=True)
        return 0
    print("| trial | source greedy hold (s) | decisions | recorded hold share | return mean / sd "
          "| fit RMSE | greedy = recorded | median margin | target greedy hold (s) |")
    print("|---|---|---|---|---|---|---|---|---|")
    rows = []
    for t in range(args.first, args.first + args.trials):
        r = run_trial(args.scenario, t, args.episodes, args.quick)
        rows.append(r)
        print(f"| {t} | {r['source_greedy_hold_s']:.2f} | {r['decisions']} | "
              f"{r['recorded_hold_share']:.3f} | {r['return_mean']:.1f} / {r['return_sd']:.1f} | "
              f"{r['fit_train_rmse']:.1f} | {r['fit']['greedy_is_recorded']:.3f} | "
              f"{r['fit']['median_margin']:.2f} | {r['target_greedy_hold_s']:.2f} |", flush=True)
        if args.out:  # row by row, so a stopped run keeps what it measured
            with open(args.out, "x" if len(rows) == 1 else "a") as f:
                f.write(json.dumps(r) + "\n")
    return 0


if __name__ == "__main__":
    sys.exit(main())
