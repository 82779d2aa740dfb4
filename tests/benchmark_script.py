"""Import a script of benchmarks/ as a module, for tests of its functions."""

import importlib.util
from pathlib import Path

BENCHMARKS = Path(__file__).resolve().parents[1] / "benchmarks"


def load_benchmark(name: str):
    """benchmarks/NAME.py as a module (it is not a package)."""
    spec = importlib.util.spec_from_file_location(name, BENCHMARKS / f"{name}.py")
    mod = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(mod)
    return mod


def runner_trial(scenario_path: str, method: str):
    """The experiment runner's trial 0 of the quick scenario's `method` arm, and the hold times
    of its recording phase: what a benchmark repeating a trial's phases must reproduce."""
    import numpy as np

    from transfer_tools.experiments.config import load
    from transfer_tools.experiments.trials import run_trial
    sc = load(scenario_path, quick=True)
    arm = next(x for x in sc.arms if x.method == method)
    runner = run_trial(sc, arm.name, 0)
    return runner, runner.hold_time_s[np.array(runner.phase) == "collect"]
