"""Feed-forward networks as flat arrays, and their njit forward pass (network policies in the kernel).

A NetworkTable holds many networks. Network q evaluates its nodes e = eval_start[q] ..
eval_start[q+1]-1 in that order: values[node[e]] = act(bias[e] + response[e] * s), s the sum of
values[src[l]] * weight[l] over its links l = link_start[e] .. link_start[e+1]-1, left to right
from 0.0 (Python 3.11's ``sum``). The inputs are slots 0..n_inputs-1, the outputs the next
n_outputs slots (0.0 unless evaluated), hidden nodes after them. The activations are
neat-python's (same clamps, same libm calls), so a table made from a neat-python
FeedForwardNetwork acts as ``argmax(net.activate(x))`` does, bit for bit.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
from numba import njit

ACTIVATIONS = {"tanh": 0, "sigmoid": 1, "relu": 2, "identity": 3}
"""activation name -> id in NetworkTable.act"""


@dataclass(frozen=True)
class NetworkTable:
    """Many feed-forward networks in flat arrays (module docstring)."""

    n_inputs: int
    n_outputs: int
    n_slots: int
    """values slots of the largest network (inputs, outputs, hidden nodes)"""
    eval_start: np.ndarray
    node: np.ndarray
    act: np.ndarray
    bias: np.ndarray
    response: np.ndarray
    link_start: np.ndarray
    src: np.ndarray
    weight: np.ndarray

    @property
    def n_networks(self) -> int:
        return len(self.eval_start) - 1

    @property
    def arrays(self) -> tuple:
        """The arrays in the order network_argmax takes them."""
        return (self.eval_start, self.node, self.act, self.bias, self.response, self.link_start,
                self.src, self.weight)


@njit(cache=True)
def _activate(kind, z):
    """neat.activations' tanh/sigmoid/relu/identity, with Python's min/max order of comparison."""
    if kind == 0 or kind == 1:
        t = (2.5 if kind == 0 else 5.0) * z
        t = t if t < 60.0 else 60.0  # min(60.0, t)
        t = t if t > -60.0 else -60.0  # max(-60.0, t)
        if kind == 0:
            return math.tanh(t)
        return 1.0 / (1.0 + math.exp(-t))
    if kind == 2:
        return z if z > 0.0 else 0.0
    return z


@njit(cache=True)
def network_argmax(q, x, values, n_out, eval_start, node, act, bias, response, link_start, src,
                   weight):
    """Index of network q's highest output on inputs x (the first one on ties or NaN, as
    np.argmax); values is scratch of at least the table's n_slots."""
    n_in = x.shape[0]
    for j in range(n_in):
        values[j] = x[j]
    for j in range(n_out):
        values[n_in + j] = 0.0
    for e in range(eval_start[q], eval_start[q + 1]):
        s = 0.0
        for li in range(link_start[e], link_start[e + 1]):
            s += values[src[li]] * weight[li]
        values[node[e]] = _activate(act[e], bias[e] + response[e] * s)
    best = 0
    for j in range(n_out):
        v = values[n_in + j]
        if v != v:
            return j
        if v > values[n_in + best]:
            best = j
    return best
