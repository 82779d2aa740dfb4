"""`nn`: Sarsa(0) with a small fully connected torch network as the Q approximator.

Inputs are the state variables (distances / region size, angles / 180), one linear output per
action scaled by `q_scale` cycles, semi-gradient Sarsa with plain SGD (gamma = 1). The torch
module holds the parameters (and defines the model, state_dict, checkpoints); the per-decision
forward/backward runs in numpy on views of the same memory, ~10x faster than torch calls for a
network this small (tests check it against torch autograd). Seeded and deterministic.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any, ClassVar

import numpy as np
import torch

from keeper_agents.representations.base import ValueRepresentation
from keeper_agents.representations.input_scaling import default_input_scale

_ACTIVATIONS = {"tanh": torch.nn.Tanh, "sigmoid": torch.nn.Sigmoid, "relu": torch.nn.ReLU}
# numpy activation and its derivative expressed through the activation's output h (or input z)
_NP_ACT = {
    "tanh": (np.tanh, lambda z, h: 1.0 - h * h),
    "sigmoid": (lambda z: 1.0 / (1.0 + np.exp(-z)), lambda z, h: h * (1.0 - h)),
    "relu": (lambda z: np.maximum(z, 0.0), lambda z, h: (z > 0.0).astype(np.float64)),
}


@dataclass(frozen=True)
class NnParams:
    """Neural-network Sarsa parameters (sizes as in the paper's example: 20 hidden units)."""

    LIMITS: ClassVar[dict[str, str]] = {
        "hidden": "[1, 4096]", "learning_rate": "(0, 1]", "q_scale": "(0, 1e6]",
        "epsilon": "[0, 1]"}
    """allowed interval of each numeric field (keepaway_sim.validation)"""
    CHOICES: ClassVar[dict[str, tuple[str, ...]]] = {"activation": ("tanh", "sigmoid", "relu")}

    hidden: tuple[int, ...] = (20,)
    """hidden layer sizes"""
    activation: str = "tanh"
    """hidden activation: tanh, sigmoid or relu"""
    learning_rate: float = 0.05
    """SGD step size on the scaled squared TD error"""
    q_scale: float = 100.0
    """network outputs are Q / q_scale (cycles), keeping targets near 1"""
    epsilon: float = 0.01
    """exploration rate"""


def build_network(n_in: int, n_out: int, p: NnParams, generator: torch.Generator):
    """The MLP, initialised from `generator` (uniform +-1/sqrt(fan_in), as torch's default)."""
    if p.activation not in _ACTIVATIONS:
        raise ValueError(f"activation must be one of {sorted(_ACTIVATIONS)}, got {p.activation!r}")
    layers: list[torch.nn.Module] = []
    sizes = [n_in, *p.hidden, n_out]
    for i in range(len(sizes) - 1):
        lin = torch.nn.Linear(sizes[i], sizes[i + 1], dtype=torch.float64)
        bound = 1.0 / np.sqrt(sizes[i])
        with torch.no_grad():
            lin.weight.uniform_(-bound, bound, generator=generator)
            lin.bias.uniform_(-bound, bound, generator=generator)
        layers.append(lin)
        if i < len(sizes) - 2:
            layers.append(_ACTIVATIONS[p.activation]())
    return torch.nn.Sequential(*layers)


class NeuralNet(ValueRepresentation):
    """Semi-gradient Sarsa(0) with an MLP Q(s, .)."""

    name = "nn"
    Params = NnParams
    offline_batch = 16  # tuples per offline (train_toward) step; online Sarsa stays per tuple

    def __init__(self, task, params=None, seed: int = 0):
        super().__init__(task, params, seed)
        p = self.params
        if p.learning_rate <= 0 or p.q_scale <= 0 or not 0 <= p.epsilon <= 1:
            raise ValueError(f"need learning_rate > 0, q_scale > 0, 0 <= epsilon <= 1: {p}")
        if any(int(h) < 1 for h in p.hidden):
            raise ValueError(f"hidden sizes must be positive, got {p.hidden}")
        torch.set_num_threads(1)
        gen = torch.Generator().manual_seed(self.seed)
        self.net = build_network(self.n_inputs, self.n_actions, p, gen)
        self.input_scale = torch.as_tensor(default_input_scale(task), dtype=torch.float64)
        self._bind_views()
        self._cache: tuple[bytes, np.ndarray] | None = None

    def _bind_views(self) -> None:
        """numpy views (shared memory) of every layer's weight and bias."""
        lin = [m for m in self.net if isinstance(m, torch.nn.Linear)]
        self._layers = [(m.weight.detach().numpy(), m.bias.detach().numpy()) for m in lin]
        self._inv_scale = 1.0 / self.input_scale.numpy()
        self._act, self._dact = _NP_ACT[self.params.activation]

    def _forward(self, state) -> tuple[list[np.ndarray], list[np.ndarray], np.ndarray]:
        """Layer inputs, pre-activations and the scaled output of the network."""
        h = np.asarray(state, dtype=np.float64) * self._inv_scale
        inputs, pre = [], []
        for w, b in self._layers[:-1]:
            inputs.append(h)
            z = w @ h + b
            pre.append(z)
            h = self._act(z)
        inputs.append(h)
        w, b = self._layers[-1]
        return inputs, pre, w @ h + b

    def q_values(self, state: np.ndarray) -> np.ndarray:
        key = np.asarray(state, dtype=np.float64).tobytes()
        if self._cache is not None and self._cache[0] == key:
            return self._cache[1].copy()
        q = self._forward(state)[2] * self.params.q_scale
        self._cache = (key, q)
        return q.copy()

    def _step(self, state, action: int, target: float) -> float:
        """One SGD step on 0.5 * ((target - Q) / q_scale)^2; returns target - Q before."""
        inputs, pre, out = self._forward(state)
        err = target / self.params.q_scale - out[action]
        lr = self.params.learning_rate
        # gradient of the loss wrt each layer's output, from the top (only output `action`)
        w_top, b_top = self._layers[-1]
        grads = []
        g = err * w_top[action]  # -dloss/dh for the last hidden layer (weights before the step)
        for i in range(len(self._layers) - 2, -1, -1):
            z = pre[i]
            delta = g * self._dact(z, inputs[i + 1])
            grads.append((i, delta))
            if i > 0:
                g = self._layers[i][0].T @ delta
        w_top[action] += lr * err * inputs[-1]
        b_top[action] += lr * err
        for i, delta in grads:
            w, b = self._layers[i]
            w += lr * np.outer(delta, inputs[i])
            b += lr * delta
        self._cache = None
        return float(err) * self.params.q_scale

    def update_toward_batch(self, states, actions, targets) -> np.ndarray:
        """One SGD step on the minibatch's summed loss (learning_rate per tuple, as `_step`);
        returns target - Q before, per tuple."""
        x = np.asarray(states, dtype=np.float64) * self._inv_scale
        actions = np.asarray(actions, dtype=np.int64)
        inputs, pre = [], []
        for w, b in self._layers[:-1]:
            inputs.append(x)
            z = x @ w.T + b
            pre.append(z)
            x = self._act(z)
        inputs.append(x)
        w_top, b_top = self._layers[-1]
        rows = np.arange(len(actions))
        err = np.asarray(targets, dtype=np.float64) / self.params.q_scale - \
            (x @ w_top.T + b_top)[rows, actions]
        e = np.zeros((len(actions), len(b_top)))
        e[rows, actions] = err
        lr = self.params.learning_rate
        grads = [(len(self._layers) - 1, e)]
        g = e @ w_top  # weights before the step
        for i in range(len(self._layers) - 2, -1, -1):
            delta = g * self._dact(pre[i], inputs[i + 1])
            grads.append((i, delta))
            if i > 0:
                g = delta @ self._layers[i][0]
        for i, delta in grads:
            w, b = self._layers[i]
            w += lr * (delta.T @ inputs[i])
            b += lr * delta.sum(axis=0)
        self._cache = None
        return err * self.params.q_scale

    def learn(self, state, action, reward, next_state, next_action) -> None:
        target = float(reward)
        if next_state is not None:
            target += float(self.q_values(next_state)[next_action])
        self._step(state, action, target)

    def update_toward(self, state, action, target) -> float:
        return self._step(state, action, float(target))

    def state_arrays(self) -> dict[str, np.ndarray]:
        return {k: v.detach().numpy().copy() for k, v in self.net.state_dict().items()}

    def restore(self, arrays: dict[str, np.ndarray], state: dict[str, Any]) -> None:
        self.net.load_state_dict({k: torch.from_numpy(np.array(v)) for k, v in arrays.items()})
        self._bind_views()
        self._cache = None
        self._restore_rng(state)
