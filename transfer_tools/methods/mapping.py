"""Inter-task mappings (rho_X, rho_A) from target-task to source-task variables and actions.

A mapping is a JSON data file (see `mappings/3v2_to_4v3.json`): `source_task`, `target_task`,
`state` (for each target state variable, the source variable it is built from) and `action`
(for each target action, the source action it corresponds to). Used by Algorithm 2d.
"""
from __future__ import annotations

import json
import os
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from keepaway_sim import TaskConfig
from transfer_tools.errors import MappingError

MAPPINGS_DIR = Path(__file__).parent / "mappings"


@dataclass(frozen=True)
class InterTaskMapping:
    """rho_X and rho_A as index arrays, target index -> source index."""

    name: str
    source_task: str
    target_task: str
    state: np.ndarray  # (target n_state_vars,) source variable indices
    action: np.ndarray  # (target n_actions,) source action indices

    def map_states(self, source_states: np.ndarray) -> np.ndarray:
        """Source-task state vectors (N, n_src) -> target-task vectors (N, n_tgt)."""
        return np.asarray(source_states, dtype=np.float64)[..., self.state]

    def target_actions_of(self, source_action: int) -> np.ndarray:
        """The target actions that map to a source action."""
        return np.flatnonzero(self.action == source_action)

    def map_q_values(self, source_q: np.ndarray) -> np.ndarray:
        """Q over source actions (N, n_src_act) -> Q over target actions (N, n_tgt_act)."""
        return np.asarray(source_q, dtype=np.float64)[..., self.action]


def _indices(path: str, key: str, values, length: int, bound: int) -> np.ndarray:
    if not isinstance(values, list) or not all(isinstance(v, int) for v in values):
        raise MappingError(f"{path}: {key!r} must be a list of integers")
    if len(values) != length:
        raise MappingError(f"{path}: {key!r} has {len(values)} entries, the target task needs "
                           f"{length}")
    bad = [v for v in values if not 0 <= v < bound]
    if bad:
        raise MappingError(f"{path}: {key!r} entries {bad} out of range 0..{bound - 1} of the "
                           "source task")
    return np.array(values, dtype=np.int64)


def parse_mapping(data: dict, where: str = "mapping") -> InterTaskMapping:
    """Validate a mapping dict against its tasks' sizes."""
    missing = [k for k in ("source_task", "target_task", "state", "action") if k not in data]
    if missing:
        raise MappingError(f"{where}: missing keys {missing}")
    try:
        src = TaskConfig.from_name(data["source_task"])
        tgt = TaskConfig.from_name(data["target_task"])
    except ValueError as exc:
        raise MappingError(f"{where}: {exc}") from None
    state = _indices(where, "state", data["state"], tgt.n_state_vars, src.n_state_vars)
    action = _indices(where, "action", data["action"], tgt.n_actions, src.n_actions)
    return InterTaskMapping(str(data.get("name", Path(where).stem)), src.name, tgt.name,
                            state, action)


def load_mapping(path_or_name: str | os.PathLike) -> InterTaskMapping:
    """A mapping file, or the name of a bundled one (e.g. `3v2_to_4v3`)."""
    path = Path(path_or_name)
    if not path.is_file():
        bundled = MAPPINGS_DIR / f"{path_or_name}.json"
        if not bundled.is_file():
            names = sorted(p.stem for p in MAPPINGS_DIR.glob("*.json"))
            raise MappingError(f"{path}: no such mapping file; bundled mappings: {names}")
        path = bundled
    try:
        data = json.loads(path.read_text())
    except (OSError, ValueError) as exc:
        raise MappingError(f"{path}: unreadable mapping file ({exc})") from None
    if not isinstance(data, dict):
        raise MappingError(f"{path}: a mapping file holds a JSON object")
    return parse_mapping(data, str(path))


def default_mapping(source_task: str, target_task: str) -> InterTaskMapping:
    """The bundled mapping between two tasks."""
    return load_mapping(f"{source_task}_to_{target_task}")
