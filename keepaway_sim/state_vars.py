"""The Keepaway state vector seen by keeper K1: 4n + 2m - 3 distances and angles, reference order.

K2..Kn are the other keepers sorted by distance to K1, T1..Tm the takers sorted likewise (ties
to the lower id), C the region centre (the origin). Order: dist(K1,C); dist(K1,Ki); dist(K1,Tj);
dist(Ki,C); dist(Tj,C); min_j dist(Ki,Tj); min_j ang(Ki,K1,Tj) in degrees (0..180).
"""

from __future__ import annotations

import math

import numpy as np
from numba import njit


@njit(cache=True)
def sort_by_distance(pos, k, first, count, skip, out):
    """Write into out[:] the ids first..first+count-1 (minus ``skip``) sorted by distance to k.

    Insertion sort on a handful of players; stable, so ties keep the lower id first.
    """
    c = 0
    dists = np.empty(count)
    for j in range(first, first + count):
        if j == skip:
            continue
        d = (pos[j, 0] - pos[k, 0]) ** 2 + (pos[j, 1] - pos[k, 1]) ** 2
        p = c
        while p > 0 and dists[p - 1] > d:
            dists[p] = dists[p - 1]
            out[p] = out[p - 1]
            p -= 1
        dists[p] = d
        out[p] = j
        c += 1
    return c


@njit(cache=True, inline="always")
def _dist(pos, a, b):
    return math.sqrt((pos[a, 0] - pos[b, 0]) ** 2 + (pos[a, 1] - pos[b, 1]) ** 2)


@njit(cache=True, inline="always")
def _dist_c(pos, a):
    return math.sqrt(pos[a, 0] ** 2 + pos[a, 1] ** 2)


@njit(cache=True, inline="always")
def _angle_at(pos, apex, a, b):
    """Angle a-apex-b in degrees, 0..180."""
    ax = pos[a, 0] - pos[apex, 0]
    ay = pos[a, 1] - pos[apex, 1]
    bx = pos[b, 0] - pos[apex, 0]
    by = pos[b, 1] - pos[apex, 1]
    return abs(math.atan2(ax * by - ay * bx, ax * bx + ay * by)) * 180.0 / math.pi


@njit(cache=True)
def state_vector_into(pos, k, n, m, out):
    """Fill out (length 4n + 2m - 3) with keeper k as K1, in the module docstring's order."""
    mates = np.empty(n, dtype=np.int64)
    takers = np.empty(m, dtype=np.int64)
    sort_by_distance(pos, k, 0, n, k, mates)
    sort_by_distance(pos, k, n, m, -1, takers)
    out[0] = _dist_c(pos, k)
    o = 1
    for i in range(n - 1):
        out[o + i] = _dist(pos, k, mates[i])
    o += n - 1
    for j in range(m):
        out[o + j] = _dist(pos, k, takers[j])
    o += m
    for i in range(n - 1):
        out[o + i] = _dist_c(pos, mates[i])
    o += n - 1
    for j in range(m):
        out[o + j] = _dist_c(pos, takers[j])
    o += m
    for i in range(n - 1):
        best = 1e18
        for j in range(m):
            best = min(best, _dist(pos, mates[i], takers[j]))
        out[o + i] = best
    o += n - 1
    for i in range(n - 1):
        best = 1e18
        for j in range(m):
            best = min(best, _angle_at(pos, k, mates[i], takers[j]))
        out[o + i] = best


@njit(cache=True)
def state_vector(pos, k, n, m):
    """New state vector of keeper k as K1."""
    out = np.empty(4 * n + 2 * m - 3)
    state_vector_into(pos, k, n, m, out)
    return out


@njit(cache=True)
def state_vectors_batch(wpos_b, n, m, out):
    """out[b, k] = state vector of keeper k in game b from its world model wpos_b[b, k]."""
    for b in range(wpos_b.shape[0]):
        for k in range(n):
            state_vector_into(wpos_b[b, k], k, n, m, out[b, k])


def state_of(positions: np.ndarray, keeper: int, n_keepers: int, n_takers: int) -> np.ndarray:
    """State vector of ``keeper`` from world positions (P+1, 2): keepers, takers, ball."""
    pos = np.ascontiguousarray(positions, dtype=np.float64)
    return state_vector(pos, int(keeper), int(n_keepers), int(n_takers))
