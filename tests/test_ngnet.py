"""NGnet positioner: sigma (eq. 4) by brute force, activations by the formula, gradient descent with
momentum against a hand-written update loop and against the linear least-squares solution."""

from __future__ import annotations

import json
import math
from pathlib import Path

import numpy as np
import pytest

from formations.model import FormationError
from formations.ngnet import NGnetPositioner

NORMAL = "reference/formations/helios-base/formations-dt/normal-formation.conf"


def spread_points(rng: np.random.Generator, n: int, min_gap: float) -> np.ndarray:
    pts: list[np.ndarray] = []
    while len(pts) < n:
        p = rng.uniform([-50, -30], [50, 30])
        if all(math.dist(p, q) > min_gap for q in pts):
            pts.append(p)
    return np.array(pts)


def brute_sigma(c: np.ndarray) -> float:
    nn = [min(math.dist(a, b) for k, b in enumerate(c) if k != i) for i, a in enumerate(c)]
    return sum(nn) / len(nn)


def brute_activation(x, c, sigma):
    g = [math.exp(-((x[0] - ci[0]) ** 2 + (x[1] - ci[1]) ** 2) / (2 * sigma**2)) for ci in c]
    s = sum(g)
    return np.array([v / s for v in g])


@pytest.fixture
def small() -> tuple[np.ndarray, np.ndarray]:
    rng = np.random.default_rng(0)
    balls = spread_points(rng, 12, 8.0)
    return balls, rng.uniform(-40, 40, (12, 11, 2))


def test_sigma_is_scaled_mean_nearest_neighbour_distance(small) -> None:
    balls, players = small
    for scale in (1.0, 2.8):
        net = NGnetPositioner(balls, players, sigma_scale=scale)
        assert abs(net.sigma - scale * brute_sigma(balls)) < 1e-9


def test_output_is_normalised_gaussian_blend(small) -> None:
    balls, players = small
    net = NGnetPositioner(balls, players, max_epochs=50)
    rng = np.random.default_rng(1)
    for x in rng.uniform(-60, 60, (20, 2)):
        got = net.positions(tuple(x))
        want = (brute_activation(x, balls, net.sigma) @ net.weights).reshape(11, 2)
        np.testing.assert_allclose(got, want, atol=1e-9)
    # Far from every centre the nearest centre dominates (no 0/0).
    far = net.positions((1e4, 0.0))
    assert np.isfinite(far).all()


def test_momentum_updates_match_hand_written_loop(small) -> None:
    balls, players = small
    epochs = 7
    net = NGnetPositioner(balls, players, max_epochs=epochs, tol=1e-300, eta=0.1, alpha=0.5)
    net.train()
    assert net.epochs == epochs
    n = len(balls)
    b = np.array([brute_activation(c, balls, net.sigma) for c in balls])
    t = players.reshape(n, -1)
    w = t.copy()
    dw = np.zeros_like(w)
    for _ in range(epochs):
        grad = np.zeros_like(w)
        for s in range(n):  # E = 1/2 sum_s |b_s . W - t_s|^2, gradient summed over the samples
            grad += np.outer(b[s], b[s] @ w - t[s])
        dw = 0.5 * dw - 0.1 * grad
        w = w + dw
    np.testing.assert_allclose(net.weights, w, atol=1e-9)
    rms = math.sqrt(np.mean(np.sum(((b @ w - t).reshape(n, 11, 2)) ** 2, axis=2)))
    assert abs(net.training_error - rms) < 1e-9


def test_gradient_descent_converges_to_least_squares(small) -> None:
    balls, players = small
    net = NGnetPositioner(balls, players, sigma_scale=0.5, tol=1e-10, max_epochs=20000)
    net.train()
    assert net.epochs < 20000
    b = np.array([brute_activation(c, balls, net.sigma) for c in balls])
    w_ls, *_ = np.linalg.lstsq(b, players.reshape(len(balls), -1), rcond=None)
    np.testing.assert_allclose(net.weights, w_ls, atol=1e-6)
    assert net.training_error < 1e-6
    np.testing.assert_allclose(net.positions(balls), players, atol=1e-6)


def test_error_falls_with_epochs_on_an_ill_conditioned_net() -> None:
    """Wide units (scale 2.8) make B ill-conditioned: GD stops at the epoch cap, error still falling."""
    rng = np.random.default_rng(5)
    balls = spread_points(rng, 10, 10.0)
    players = rng.uniform(-40, 40, (10, 11, 2))
    errs = []
    for cap in (10, 100, 1000):
        net = NGnetPositioner(balls, players, sigma_scale=2.8, tol=1e-12, max_epochs=cap)
        net.train()
        assert net.epochs == cap
        errs.append(net.training_error)
    assert errs[0] > errs[1] > errs[2] > 0


def test_lazy_deterministic_and_batch(small) -> None:
    balls, players = small
    a = NGnetPositioner(balls, players)
    assert a.weights is None and math.isnan(a.training_error)
    q = np.random.default_rng(2).uniform(-60, 60, (300, 2))
    out = a.positions(q)
    assert a.weights is not None and a.epochs > 0
    b = NGnetPositioner(balls, players)
    np.testing.assert_array_equal(b.positions(q), out)
    single = np.array([a.positions(tuple(p)) for p in q[:30]])
    np.testing.assert_allclose(out[:30], single, atol=1e-9)
    out[:] = 0
    np.testing.assert_array_equal(a.positions(q[:5]), b.positions(q[:5]))


def test_reference_file_trains(shared_dir: Path) -> None:
    data = json.loads((shared_dir / NORMAL).read_text())["data"]
    balls = np.array([[s["ball"]["x"], s["ball"]["y"]] for s in data])
    players = np.array([[[s[str(u)]["x"], s[str(u)]["y"]] for u in range(1, 12)] for s in data])
    net = NGnetPositioner(balls, players, sigma_scale=2.8, max_epochs=3000)
    net.train()
    assert net.epochs <= 3000 and np.isfinite(net.training_error)
    err = net.positions(balls) - players
    assert abs(math.sqrt(np.mean(np.sum(err**2, axis=2))) - net.training_error) < 1e-9


@pytest.mark.parametrize(
    ("opts", "match"),
    [
        ({"sigma": 3.0}, "unknown NGnet option 'sigma'"),
        ({"eta": -1.0}, "eta must be a positive"),
        ({"alpha": 1.0}, "alpha must be in"),
        ({"max_epochs": 0}, "max_epochs"),
        ({"sigma_scale": float("nan")}, "sigma_scale"),
    ],
)
def test_bad_options(small, opts, match) -> None:
    balls, players = small
    with pytest.raises(FormationError, match=match):
        NGnetPositioner(balls, players, **opts)


def test_divergence_is_reported(small) -> None:
    balls, players = small
    with pytest.raises(FormationError, match="diverged"):
        NGnetPositioner(balls, players, eta=50.0, sigma_scale=3.0).train()


def test_single_sample_is_constant() -> None:
    vals = np.arange(22.0).reshape(1, 11, 2)
    net = NGnetPositioner([[1.0, 2.0]], vals)
    np.testing.assert_allclose(net.positions((40.0, -20.0)), vals[0])
