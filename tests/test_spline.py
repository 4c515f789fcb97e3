"""Hermite segments: end conditions, the scipy oracle, derivatives by finite differences."""

from __future__ import annotations

import numpy as np
import pytest
from scipy.interpolate import CubicHermiteSpline

from quadgait_env.errors import QuadGaitError
from quadgait_env.gait.spline import cubic_hermite, quintic_hermite

RNG = np.random.default_rng(1234)


def _random_ends(dim: int, n: int) -> list[tuple[float, float, np.ndarray, ...]]:
    cases = []
    for _ in range(n):
        t0 = RNG.uniform(-5.0, 5.0)
        duration = RNG.uniform(0.01, 3.0)
        cases.append((t0, duration, *(RNG.normal(size=dim) for _ in range(6))))
    return cases


@pytest.mark.parametrize("case", _random_ends(3, 50))
def test_cubic_endpoints_and_slopes_exact(case: tuple) -> None:
    t0, T, p0, p1, v0, v1, _, _ = case
    seg = cubic_hermite(t0, T, p0, p1, v0, v1)
    np.testing.assert_allclose(seg(t0), p0, rtol=0, atol=1e-12)
    np.testing.assert_allclose(seg(t0 + T), p1, rtol=0, atol=1e-11)
    np.testing.assert_allclose(seg(t0, 1), v0, rtol=0, atol=1e-11)
    np.testing.assert_allclose(seg(t0 + T, 1), v1, rtol=0, atol=1e-10)


@pytest.mark.parametrize("case", _random_ends(3, 50))
def test_cubic_equals_scipy(case: tuple) -> None:
    t0, T, p0, p1, v0, v1, _, _ = case
    seg = cubic_hermite(t0, T, p0, p1, v0, v1)
    oracle = CubicHermiteSpline([t0, t0 + T], np.stack([p0, p1]), np.stack([v0, v1]))
    for t in np.linspace(t0, t0 + T, 17):
        for nu in (0, 1, 2):
            np.testing.assert_allclose(seg(t, nu), oracle(t, nu), rtol=1e-9, atol=1e-9)


@pytest.mark.parametrize("case", _random_ends(2, 30))
def test_quintic_matches_all_end_conditions(case: tuple) -> None:
    t0, T, p0, p1, v0, v1, a0, a1 = case
    seg = quintic_hermite(t0, T, p0, p1, v0, v1, a0, a1)
    for t, want in ((t0, (p0, v0, a0)), (t0 + T, (p1, v1, a1))):
        for nu, value in enumerate(want):
            np.testing.assert_allclose(seg(t, nu), value, rtol=1e-9, atol=1e-9)


@pytest.mark.parametrize("make", [cubic_hermite, quintic_hermite])
def test_derivatives_equal_finite_differences(make: object) -> None:
    t0, T, p0, p1, v0, v1, a0, a1 = _random_ends(3, 1)[0]
    args = (p0, p1, v0, v1) if make is cubic_hermite else (p0, p1, v0, v1, a0, a1)
    seg = make(t0, T, *args)  # type: ignore[operator]
    h = 1e-6 * T
    for t in np.linspace(t0 + 0.1 * T, t0 + 0.9 * T, 9):
        fd1 = (seg(t + h) - seg(t - h)) / (2 * h)
        fd2 = (seg(t + h, 1) - seg(t - h, 1)) / (2 * h)
        np.testing.assert_allclose(seg(t, 1), fd1, rtol=1e-6, atol=1e-6)
        np.testing.assert_allclose(seg(t, 2), fd2, rtol=1e-6, atol=1e-5)


def test_matrix_form_of_the_seed_on_unit_time() -> None:
    # With T = 1 the segment is the seed's H(t) = [t³ t² t 1] M [p0 p1 δp0 δp1]ᵀ.
    p0, p1, d0, d1 = 1.0, 3.0, -2.0, 0.5
    seg = cubic_hermite(0.0, 1.0, [p0], [p1], [d0], [d1])
    M = np.array([[2, -2, 1, 1], [-3, 3, -2, -1], [0, 0, 1, 0], [1, 0, 0, 0]], dtype=float)
    for t in np.linspace(0, 1, 11):
        want = np.array([t**3, t**2, t, 1.0]) @ M @ np.array([p0, p1, d0, d1])
        assert seg(t)[0] == pytest.approx(want, abs=1e-14)


def test_bad_segments_raise() -> None:
    with pytest.raises(QuadGaitError, match="duration"):
        cubic_hermite(0.0, 0.0, [0.0], [1.0], [0.0], [0.0])
    with pytest.raises(QuadGaitError, match="finite"):
        cubic_hermite(0.0, 1.0, [np.nan], [1.0], [0.0], [0.0])
    seg = cubic_hermite(0.0, 1.0, [0.0], [1.0], [0.0], [0.0])
    with pytest.raises(QuadGaitError, match="nu"):
        seg(0.5, 3)


def test_list_evaluation_and_fast_cubic_equal_the_array_forms() -> None:
    from quadgait_env.gait.spline import cubic_hermite_fast

    t0, T, p0, p1, v0, v1, _, _ = _random_ends(3, 1)[0]
    seg = cubic_hermite(t0, T, p0, p1, v0, v1)
    fast = cubic_hermite_fast(t0, T, p0.tolist(), p1.tolist(), v0.tolist(), v1.tolist())
    for t in np.linspace(t0, t0 + T, 7):
        for nu in (0, 1, 2):
            np.testing.assert_allclose(fast.values(t, nu), seg(t, nu), rtol=1e-12, atol=1e-12)
            np.testing.assert_allclose(seg.values(t, nu), seg(t, nu), rtol=0, atol=0)
