"""Neural-network Sarsa: forward and backward on fixed inputs, seeded initialisation."""

import numpy as np
import pytest
import torch

from keeper_agents.representations import make_representation


def layers(rep):
    lin = [m for m in rep.net if isinstance(m, torch.nn.Linear)]
    return [(m.weight.detach().numpy().copy(), m.bias.detach().numpy().copy()) for m in lin]


def test_forward_matches_a_hand_computation(task, states):
    rep = make_representation("nn", task, {"hidden": [5]}, seed=3)
    (w1, b1), (w2, b2) = layers(rep)
    x = states[0] / rep.input_scale.numpy()
    expect = (w2 @ np.tanh(w1 @ x + b1) + b2) * 100.0
    np.testing.assert_allclose(rep.q_values(states[0]), expect, rtol=1e-12)


def test_backward_is_the_gradient_of_the_scaled_td_error(task, states):
    rep = make_representation("nn", task, {"hidden": [5], "learning_rate": 0.1}, seed=3)
    (w1, b1), (w2, b2) = layers(rep)
    s = states[1]
    x = s / rep.input_scale.numpy()
    h = np.tanh(w1 @ x + b1)
    q = (w2 @ h + b2) * 100.0
    rep.learn(s, 2, 30, None, None)
    err = (30 - q[2]) / 100.0  # loss 0.5 * err^2 on the scaled output
    (nw1, nb1), (nw2, nb2) = layers(rep)
    expect_w2 = w2.copy()
    expect_w2[2] += 0.1 * err * h
    np.testing.assert_allclose(nw2, expect_w2, rtol=1e-10, atol=1e-14)
    np.testing.assert_allclose(nb2 - b2, [0, 0, 0.1 * err], atol=1e-14)
    grad_h = err * w2[2] * (1 - h ** 2)
    np.testing.assert_allclose(nw1 - w1, 0.1 * np.outer(grad_h, x), rtol=1e-9, atol=1e-14)
    assert abs(30 - rep.q_values(s)[2]) < abs(30 - q[2])


def test_same_seed_same_network_other_seed_other_network(task, states):
    a, b, c = (make_representation("nn", task, seed=s) for s in (7, 7, 8))
    np.testing.assert_array_equal(a.q_values(states[0]), b.q_values(states[0]))
    assert not np.allclose(a.q_values(states[0]), c.q_values(states[0]))


def test_bad_network_parameters_are_rejected(task):
    with pytest.raises(ValueError, match="activation: must be one of"):
        make_representation("nn", task, {"activation": "softsign"})
    with pytest.raises(ValueError, match=r"hidden\[0\]: must be in \[1, 4096\]"):
        make_representation("nn", task, {"hidden": [0]})


@pytest.mark.parametrize("activation", ["tanh", "sigmoid", "relu"])
def test_numpy_step_equals_torch_autograd(task, states, activation):
    p = {"hidden": [6, 4], "activation": activation, "learning_rate": 0.2}
    rep = make_representation("nn", task, p, seed=9)
    ref = make_representation("nn", task, p, seed=9).net
    x = torch.as_tensor(states[2]) / rep.input_scale
    out = ref(x)[1]
    np.testing.assert_allclose(rep.q_values(states[2])[1], out.item() * 100.0, rtol=1e-12)
    loss = 0.5 * (40.0 / 100.0 - out) ** 2
    loss.backward()
    with torch.no_grad():
        for w in ref.parameters():
            w -= 0.2 * w.grad
    rep.update_toward(states[2], 1, 40.0)
    for (name, a), b in zip(rep.net.state_dict().items(), ref.state_dict().values()):
        np.testing.assert_allclose(a.numpy(), b.numpy(), rtol=1e-10, atol=1e-13, err_msg=name)


@pytest.mark.parametrize("activation", ["tanh", "sigmoid", "relu"])
def test_minibatch_step_equals_torch_autograd_of_the_summed_loss(task, states, activation):
    p = {"hidden": [6, 4], "activation": activation, "learning_rate": 0.2}
    rep = make_representation("nn", task, p, seed=9)
    ref = make_representation("nn", task, p, seed=9).net
    actions, targets = np.array([1, 0, 2, 1, 1]), np.array([40.0, 10.0, 70.0, 5.0, 55.0])
    x = torch.as_tensor(states[:5]) / rep.input_scale
    out = ref(x)[torch.arange(5), torch.as_tensor(actions)]
    loss = (0.5 * (torch.as_tensor(targets) / 100.0 - out) ** 2).sum()
    loss.backward()
    with torch.no_grad():
        for w in ref.parameters():
            w -= 0.2 * w.grad
    err = rep.update_toward_batch(states[:5], actions, targets)
    np.testing.assert_allclose(err, targets - out.detach().numpy() * 100.0, rtol=1e-12)
    for (name, a), b in zip(rep.net.state_dict().items(), ref.state_dict().values()):
        np.testing.assert_allclose(a.numpy(), b.numpy(), rtol=1e-10, atol=1e-13, err_msg=name)


def test_minibatch_offline_training_fits_as_well_as_per_tuple(task):
    rng = np.random.default_rng(1)
    s = rng.uniform(0.0, 20.0, (2000, task.n_state_vars))
    a = rng.integers(0, 3, 2000)
    target = 10 + 2 * s[:, 0] + s[np.arange(2000), 1 + a]  # spans about 60 cycles
    test = rng.uniform(0.0, 20.0, (300, task.n_state_vars))
    truth = 10 + 2 * test[:, :1] + test[:, 1:4]

    def rmse(rep):
        return np.sqrt(np.mean((np.array([rep.q_values(x) for x in test]) - truth) ** 2))
    batched, per_tuple = (make_representation("nn", task, seed=0) for _ in range(2))
    per_tuple.offline_batch = 1
    before = rmse(batched)
    for rep in (batched, per_tuple):
        rep.train_toward(s, a, target, passes=4)
    assert batched.offline_batch > 1
    assert rmse(batched) < 1.25 * rmse(per_tuple) and rmse(batched) < 0.05 * before
