"""A neat-python `FeedForwardNetwork` compiled to numpy: one pass evaluates a batch of states;
and many networks compiled to a keepaway_sim.ffnet.NetworkTable, played inside the kernel.

Same node order, link order and sequential sums as `FeedForwardNetwork.activate` (Python 3.11
`sum`): BatchNetwork's outputs match it to the last bit or an ulp of exp/tanh (offline NEAT,
ORT 2b); the table's argmax matches it bit for bit (population-parallel NEAT).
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


def _kernel_activations() -> dict:
    from neat import activations
    from keepaway_sim.ffnet import ACTIVATIONS
    return {getattr(activations, f"{name}_activation"): kind for name, kind in ACTIVATIONS.items()}


def network_table(nets: list):
    """keepaway_sim.ffnet.NetworkTable of neat-python FeedForwardNetworks (network q = nets[q]),
    for playing them inside the kernel; None if one of them cannot be played there (another
    aggregation or activation than sum and tanh/sigmoid/relu/identity, or a link read before
    its node is evaluated, which activate would take from the previous call)."""
    from neat import aggregations
    from keepaway_sim.ffnet import NetworkTable
    kinds = _kernel_activations()
    if not nets:
        return None
    n_in, n_out = len(nets[0].input_nodes), len(nets[0].output_nodes)
    eval_start, node, act, bias, response, link_start, src, weight = [0], [], [], [], [], [0], [], []
    n_slots = n_in + n_out
    for net in nets:
        if len(net.input_nodes) != n_in or len(net.output_nodes) != n_out:
            return None
        slot = {k: j for j, k in enumerate(list(net.input_nodes) + list(net.output_nodes))}
        evaluated = {k for k, *_ in net.node_evals}
        ready = set(net.input_nodes) | (set(net.output_nodes) - evaluated)  # unevaluated: 0.0
        for k, f, agg, b, r, links in net.node_evals:
            if agg is not aggregations.sum_aggregation or f not in kinds or k in net.input_nodes:
                return None
            for i, w in links:
                if i not in ready:
                    return None
                src.append(slot[i])
                weight.append(float(w))
            if k not in slot:
                slot[k] = len(slot)
            ready.add(k)
            node.append(slot[k])
            act.append(kinds[f])
            bias.append(float(b))
            response.append(float(r))
            link_start.append(len(src))
        eval_start.append(len(node))
        n_slots = max(n_slots, len(slot))
    i64, f64 = np.int64, np.float64
    return NetworkTable(n_in, n_out, n_slots, np.array(eval_start, i64), np.array(node, i64),
                        np.array(act, i64), np.array(bias, f64), np.array(response, f64),
                        np.array(link_start, i64), np.array(src, i64), np.array(weight, f64))
