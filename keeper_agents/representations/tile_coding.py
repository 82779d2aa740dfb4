"""Tile-coding kernels: tile coordinates, an arithmetic hash, and grid RBF features.

Contract (as in Sutton's tiles3): scaling is done by the caller through `widths` (one tile width
per state variable, in that variable's unit). A *group* is a tuple of state-variable indices
tiled together (one variable: independent tilings; two: conjunctive). Tiling `t` of `T` shifts
dimension `j` of a group by `((t * (2j + 1)) % T) / T` tile widths (uniform offsets in 1-D,
asymmetric displacements in 2-D). The hash is pure arithmetic: the tile's (group, tiling,
coordinates) packed into 64 bits, one xor-shift-multiply mix and a multiply-shift range reduction
(no division) give a slot; the slot's n_actions weights are adjacent. No first-seen table exists,
so only the weights must be saved.
"""

import hashlib
from pathlib import Path

import numpy as np
from numba import njit
from numba.core import config as _numba_config

# numba validates cache entries by file timestamp only, and a process still running older code
# may write entries at any time: cache under a directory named after this file's source hash.
_SOURCE = Path(__file__)
_OUTER_CACHE_DIR = _numba_config.CACHE_DIR
_numba_config.CACHE_DIR = str(_SOURCE.parent / "__pycache__" / "numba" / (
    "tile_coding-" + hashlib.sha256(_SOURCE.read_bytes()).hexdigest()[:16]))

HASH_VERSION = "pack64-mix-fastrange-1"  # saved with the weights: a new hash = a new model
_MIX = np.uint64(0x9E3779B97F4A7C15)  # 2^64 / golden ratio (odd)
_COORD_MASK = np.int64((1 << 18) - 1)  # 18 bits per coordinate (+-131k tiles)


@njit(cache=True)
def _base_key(group, tiling, coords):
    """64-bit key of a tile: group (12 bits) | tiling (12) | coordinates (18 bits each)."""
    acc = np.int64(0)
    for c in coords:
        acc = (acc << np.int64(18)) ^ (np.int64(c) & _COORD_MASK)
    return (np.uint64(group) << np.uint64(52)) ^ (np.uint64(tiling) << np.uint64(40)) ^ \
        np.uint64(acc)


@njit(cache=True)
def _slot(base, n_slots):
    """Tile key -> slot in [0, n_slots): xor-shift-multiply mix, then multiply-shift range."""
    h = (base ^ (base >> np.uint64(29))) * _MIX
    return np.int64(((h >> np.uint64(32)) * np.uint64(n_slots)) >> np.uint64(32))


@njit(cache=True)
def hash_tile(group, tiling, coords, action, n_actions, table_size):
    """Index in [0, table_size) of one tile: slot(group, tiling, coords) * n_actions + action.

    A tile's weights for the different actions are adjacent (one cache line for all of Q(s, .)).
    """
    return _slot(_base_key(group, tiling, coords), table_size // n_actions) * n_actions + action


@njit(cache=True)
def tile_coordinates(state, widths, groups, n_tilings):
    """Raw integer tile coordinates, shape (n_groups, n_tilings, arity) (debugging mode)."""
    n_groups, arity = groups.shape
    out = np.empty((n_groups, n_tilings, arity), dtype=np.int64)
    for g in range(n_groups):
        for t in range(n_tilings):
            for j in range(arity):
                v = groups[g, j]
                shift = ((t * (2 * j + 1)) % n_tilings) / n_tilings
                out[g, t, j] = np.int64(np.floor(state[v] / widths[v] + shift))
    return out


@njit(cache=True)
def active_tiles(state, widths, groups, n_tilings, n_actions, table_size):
    """Hashed active tile indices for every action, shape (n_actions, n_groups * n_tilings)."""
    n_groups, arity = groups.shape
    out = np.empty((n_actions, n_groups * n_tilings), dtype=np.int64)
    shifts = np.empty((n_tilings, arity))
    for t in range(n_tilings):
        for j in range(arity):
            shifts[t, j] = ((t * (2 * j + 1)) % n_tilings) / n_tilings
    scaled = np.empty(arity)
    coords = np.empty(arity, dtype=np.int64)
    n_slots = table_size // n_actions
    for g in range(n_groups):
        for j in range(arity):
            scaled[j] = state[groups[g, j]] / widths[groups[g, j]]
        for t in range(n_tilings):
            for j in range(arity):
                coords[j] = np.int64(np.floor(scaled[j] + shifts[t, j]))
            first = _slot(_base_key(g, t, coords), n_slots) * n_actions
            for a in range(n_actions):
                out[a, g * n_tilings + t] = first + a
    return out


@njit(cache=True)
def active_tiles_q(state, widths, groups, n_tilings, n_actions, table_size, weights):
    """active_tiles and the CMAC values Q(s, a) = mean of the active weights, in one pass."""
    idx = active_tiles(state, widths, groups, n_tilings, n_actions, table_size)
    n = idx.shape[1]
    q = np.zeros(n_actions)
    for a in range(n_actions):
        s = 0.0
        for i in range(n):
            s += weights[idx[a, i]]
        q[a] = s / n
    return idx, q


@njit(cache=True)
def rbf_features(state, widths, n_tilings, sigma, n_actions, table_size):
    """Gaussian features on the 1-D tile grid: the 3 nearest tile centres per variable and tiling.

    Returns (indices (n_actions, 3 * n_vars * n_tilings), coef (3 * n_vars * n_tilings,)):
    within each (variable, tiling) the three Gaussians exp(-(d / sigma)^2 / 2) (d in tile widths)
    are normalised to sum to 1, so Q = sum(coef * w) / (n_vars * n_tilings).
    """
    n_vars = state.shape[0]
    n_feat = 3 * n_vars * n_tilings
    idx = np.empty((n_actions, n_feat), dtype=np.int64)
    coef = np.empty(n_feat, dtype=np.float64)
    coords = np.empty(1, dtype=np.int64)
    n_slots = table_size // n_actions
    k = 0
    for v in range(n_vars):
        for t in range(n_tilings):
            u = state[v] / widths[v] + t / n_tilings
            c = np.int64(np.floor(u))
            total = 0.0
            for off in range(-1, 2):
                d = u - (c + off + 0.5)
                phi = np.exp(-0.5 * (d / sigma) ** 2)
                coef[k + off + 1] = phi
                total += phi
                coords[0] = c + off
                first = _slot(_base_key(v, t, coords), n_slots) * n_actions
                for a in range(n_actions):
                    idx[a, k + off + 1] = first + a
            for j in range(3):
                coef[k + j] /= total
            k += 3
    return idx, coef


@njit(cache=True)
def linear_q(weights, idx, coef):
    """Q(s, a) = sum_i coef_i * w[idx[a, i]] for every action (coef shared by the actions)."""
    n_actions, n = idx.shape
    q = np.zeros(n_actions)
    for a in range(n_actions):
        s = 0.0
        for i in range(n):
            s += coef[i] * weights[idx[a, i]]
        q[a] = s
    return q


@njit(cache=True)
def linear_q_one(weights, idx_a, coef):
    """Q(s, a) for one action: sum_i coef_i * w[idx_a[i]]."""
    s = 0.0
    for i in range(idx_a.shape[0]):
        s += coef[i] * weights[idx_a[i]]
    return s


@njit(cache=True)
def add_scaled(weights, is_set, idx, step, scale):
    """w[idx_i] += scale * step_i (collisions accumulate); marks the weights as set."""
    for i in range(idx.shape[0]):
        weights[idx[i]] += scale * step[i]
        is_set[idx[i]] = True


@njit(cache=True)
def td_update(weights, is_set, idx_a, coef, step, alpha, target):
    """delta = target - sum(coef * w[idx_a]); w[idx_a] += alpha * delta * step; returns delta."""
    q = 0.0
    for i in range(idx_a.shape[0]):
        q += coef[i] * weights[idx_a[i]]
    delta = target - q
    for i in range(idx_a.shape[0]):
        weights[idx_a[i]] += alpha * delta * step[i]
        is_set[idx_a[i]] = True
    return delta


@njit(cache=True)
def any_unset(is_set, idx):
    """True when at least one of the indexed weights is still unset."""
    for i in range(idx.shape[0]):
        if not is_set[idx[i]]:
            return True
    return False


_numba_config.CACHE_DIR = _OUTER_CACHE_DIR
