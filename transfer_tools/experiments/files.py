"""Result files of a run: atomic writes, per-trial curve CSV + JSON, their reading back.

Layout: <out>/config.yaml (resolved scenario), <out>/trials/<arm>/trial_<i>.csv and .json
(the JSON is written last: a trial is finished when both exist), <out>/summary.json, ...
"""

from __future__ import annotations

import csv
import io
import json
from pathlib import Path
from typing import Any

import numpy as np

from keepaway_sim.outputs import atomic_write_text, child, safe_name
from transfer_tools.experiments.trials import TrialResult

CURVE_HEADER = ("phase", "phase_hours", "total_hours", "hold_time_s")


def atomic_write(path: Path, text: str) -> None:
    """Write text to a temporary file beside `path`, then rename it over `path`."""
    atomic_write_text(path, text)


def json_safe(value: Any) -> Any:
    """Plain JSON: non-finite floats (e.g. an undefined held-out error) become null."""
    if isinstance(value, float) and not np.isfinite(value):
        return None
    if isinstance(value, dict):
        return {k: json_safe(v) for k, v in value.items()}
    if isinstance(value, (list, tuple)):
        return [json_safe(v) for v in value]
    return value


def trial_paths(out: Path, arm: str, trial: int) -> tuple[Path, Path]:
    base = child(out, "trials", safe_name(arm, "arm name"), f"trial_{trial:03d}")
    return base.with_suffix(".csv"), base.with_suffix(".json")


def is_finished(out: Path, arm: str, trial: int) -> bool:
    return all(p.exists() for p in trial_paths(out, arm, trial))


def write_trial(out: Path, r: TrialResult) -> None:
    """Curve CSV (exact float repr) then the trial's JSON, each atomically."""
    buf = io.StringIO()
    w = csv.writer(buf, lineterminator="\n")
    w.writerow(CURVE_HEADER)
    for p, h, t, y in zip(r.phase, r.phase_hours.tolist(), r.total_hours.tolist(),
                          r.hold_time_s.tolist()):
        w.writerow((p, repr(h), repr(t), f"{y:.1f}"))
    csv_path, json_path = trial_paths(out, r.arm, r.trial)
    atomic_write(csv_path, buf.getvalue())
    meta = {"arm": r.arm, "trial": r.trial, "seed": r.seed, "offset_hours": r.offset_hours,
            "episodes": len(r.phase), "info": json_safe(r.info)}
    atomic_write(json_path, json.dumps(meta, indent=2, allow_nan=False) + "\n")


def read_trial(out: Path, arm: str, trial: int) -> dict[str, Any]:
    """A finished trial: its JSON fields plus the curve columns as arrays."""
    csv_path, json_path = trial_paths(out, arm, trial)
    meta = json.loads(json_path.read_text())
    with csv_path.open(newline="") as f:
        rows = list(csv.DictReader(f))
    if rows and tuple(rows[0]) != CURVE_HEADER:
        raise ValueError(f"{csv_path}: not a trial curve (columns {CURVE_HEADER})")
    meta["phase"] = np.array([r["phase"] for r in rows], dtype=str)
    for col in CURVE_HEADER[1:]:
        meta[col] = np.array([float(r[col]) for r in rows], dtype=np.float64)
    return meta


def write_rows(path: Path, header: list[str], rows: list[list[Any]]) -> None:
    """A CSV file (atomically)."""
    buf = io.StringIO()
    w = csv.writer(buf, lineterminator="\n")
    w.writerow(header)
    w.writerows(rows)
    atomic_write(path, buf.getvalue())
