"""A neat-python `FeedForwardNetwork` compiled to numpy: one pass evaluates a batch of states.

Same node order, link order and sequential sums as `FeedForwardNetwork.activate` (Python 3.11
`sum`), so outputs match it to the last bit or an ulp of exp/tanh; used by offline NEAT (ORT 2b).
"""

from __future__ import annotations

import numpy as np


def _sigmoid(z):
    return 1.0 / (1.0 + np.exp(-np.clip(5.0 * z, -60.0, 60.0)))


def _tanh(z):
    return np.tanh(np.clip(2.5 * z, -60.0, 60.0))


def _relu(z):
    return np.where(z > 0.0, z, 0.0)


def _identity(z):
    return z


# numpy twins of neat.activations by function name (others fall back to the scalar function)
_NUMPY_ACTIVATIONS = {"sigmoid_activation": _sigmoid, "tanh_activation": _tanh,
                      "relu_activation": _relu, "identity_activation": _identity}


class BatchNetwork:
    """activate_many(X (N, n_inputs)) -> (N, n_outputs), the network's outputs for every row."""

    def __init__(self, net):
        self.input_nodes = list(net.input_nodes)
        self.output_nodes = list(net.output_nodes)
        self.evals = []
        for node, act, agg, bias, response, links in net.node_evals:
            if getattr(agg, "__name__", "") != "sum_aggregation":
                raise ValueError(f"only sum aggregation is vectorised, not {agg!r}")
            f = _NUMPY_ACTIVATIONS.get(getattr(act, "__name__", ""))
            if f is None:
                f = np.vectorize(act, otypes=[np.float64])
            self.evals.append((node, f, float(bias), float(response),
                               [(i, float(w)) for i, w in links]))

    def activate_many(self, x: np.ndarray) -> np.ndarray:
        x = np.asarray(x, dtype=np.float64)
        if x.ndim != 2 or x.shape[1] != len(self.input_nodes):
            raise ValueError(f"expected (N, {len(self.input_nodes)}) inputs, got {x.shape}")
        zeros = np.zeros(len(x))
        values = {k: zeros for k in self.output_nodes}
        values.update({k: x[:, j] for j, k in enumerate(self.input_nodes)})
        for node, f, bias, response, links in self.evals:
            s = zeros
            for i, w in links:  # sequential, in link order, as sum() over the list
                s = s + values[i] * w
            values[node] = f(bias + response * s)
        return np.stack([values[k] for k in self.output_nodes], axis=1)
