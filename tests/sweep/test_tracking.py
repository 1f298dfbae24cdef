"""Tests of bearingless.sweep.tracking: crossings, veerings and the Coleman coalescence."""

from __future__ import annotations

import doctest
from collections.abc import Callable
from dataclasses import replace
from typing import Any

import numpy as np
import pytest
import scipy.optimize
from numpy.testing import assert_allclose

import bearingless.sweep.tracking
from bearingless.coupled import multiblade_names, to_fixed_frame
from bearingless.errors import BearinglessError
from bearingless.linear import Modes, modes_from_eigenvectors, second_order_modes
from bearingless.sweep import mac, track
from oracles_coleman import isotropic_rotor, rotating_matrices


def test_doctests() -> None:
    assert doctest.testmod(bearingless.sweep.tracking).failed == 0


def _refiner(
    modes_at: Callable[[float], Modes], count: int = 3
) -> Callable[[float, float], list[Modes]]:
    """refine(p_a, p_b): ``count`` equally spaced intermediate points, as documented."""

    def refine(pa: float, pb: float) -> list[Modes]:
        return [modes_at(p) for p in np.linspace(pa, pb, count + 2)[1:-1]]

    return refine


def test_mac_is_scale_invariant_and_bounded() -> None:
    rng = np.random.default_rng(0)
    a = rng.normal(size=(3, 3))
    M = a @ a.T + 3 * np.eye(3)
    modes = second_order_modes(M, 0.1 * np.eye(3), np.diag([1.0, 5.0, 9.0]), ["a", "b", "c"])
    m = mac(modes, modes, mass=M)
    # M-orthogonal shapes of a lightly damped symmetric system: MAC ~ identity
    assert_allclose(np.diag(m), 1.0, rtol=1e-12)
    assert np.all((m >= 0.0) & (m <= 1.0))
    scaled = replace(modes, vectors=modes.vectors * np.array([2.0j, -3.0, 0.5 + 0.5j]))
    assert_allclose(mac(scaled, modes, mass=M), m, atol=1e-12)
    assert_allclose(mac(modes, modes, mass=M), m.T, atol=1e-12)


def _two_oscillators(k11: float, k12: float, k22: float) -> Modes:
    K = np.array([[k11, k12], [k12, k22]])
    return second_order_modes(np.eye(2), 0.01 * np.eye(2), K, ["a", "b"])


def test_crossing_is_tracked_through_not_swapped() -> None:
    # uncoupled: omega_a = p crosses omega_b = 2 at p = 2; shapes orthogonal throughout
    def modes_at(p: float) -> Modes:
        return _two_oscillators(p**2, 0.0, 4.0)

    params = np.arange(1.05, 3.0, 0.2)
    sweep = [modes_at(p) for p in params]
    for refine in (None, _refiner(modes_at)):
        tr = track(sweep, params, refine=refine)
        a = tr.labels.index("a")
        # the "a" track follows omega = p (damped: sqrt(p^2 - 0.005^2)) through the crossing
        assert_allclose(tr.omega[:, a], np.sqrt(params**2 - 0.005**2), rtol=1e-12)
        assert_allclose(tr.omega[:, 1 - a], np.sqrt(4.0 - 0.005**2), rtol=1e-12)
        assert tr.ambiguous == ()
        crossing = int(np.flatnonzero(params < 2.0)[-1])
        assert tr.swaps == (crossing,), "a true crossing stays a swap at any step"


def test_crossing_of_modes_kept_apart_by_damping_needs_no_refinement() -> None:
    """omega_a = p crosses omega_b = 2 while sigma_a = 0.005 and sigma_b = 1.5 1/s.

    The eigenvalues never come within 1.4 1/s of each other, while each moves at most
    0.2 rad/s per step: they cannot veer within a step, so the crossing is neither a
    swap to refine nor ambiguous, and the tracks follow the shapes through it.
    """

    def modes_at(p: float) -> Modes:
        return second_order_modes(np.eye(2), np.diag([0.01, 3.0]), np.diag([p**2, 4.0]), ["a", "b"])

    params = np.arange(1.05, 3.0, 0.2)
    calls: list[tuple[float, float]] = []

    def refine(pa: float, pb: float) -> list[Modes]:
        calls.append((pa, pb))
        return [modes_at(p) for p in np.linspace(pa, pb, 5)[1:-1]]

    tr = track([modes_at(p) for p in params], params, refine=refine)
    a = tr.labels.index("a")
    assert_allclose(tr.omega[:, a], np.sqrt(params**2 - 0.005**2), rtol=1e-12)
    assert_allclose(tr.sigma[:, 1 - a], 1.5, rtol=1e-12)
    assert (tr.swaps, tr.ambiguous, tr.refined, calls) == ((), (), (), [])


def test_veering_pair_keeps_its_branch_and_exchanges_shape() -> None:
    # K = [[p^2, 0.3], [0.3, 4]]: the frequencies veer near p = 2 and the shapes exchange
    def modes_at(p: float) -> Modes:
        return _two_oscillators(p**2, 0.3, 4.0)

    fine = np.linspace(1.0, 3.0, 81)
    tr = track([modes_at(p) for p in fine], fine)
    low = int(np.argmin(tr.omega[0]))
    # each branch is "a" on one side of the veering and "b" on the other: named by the
    # label of its 41 points of 81, the lower branch "b" (it is "b" from p = 2 on)
    assert tr.labels[low] == "b"
    assert tr.labels[1 - low] == "a"
    assert tr.swaps == ()
    assert tr.ambiguous == ()
    assert np.all(tr.omega[:, low] < tr.omega[:, 1 - low]), "the lower branch stays lower"
    shapes = tr.tracked([modes_at(p) for p in fine])
    assert shapes[0][low].participation["a"] > 0.99
    assert shapes[-1][low].participation["b"] > 0.99, "the shape exchanged along the branch"

    # a step that leaps the veering looks like a crossing: reported as a swap ...
    coarse = np.array([1.0, 1.5, 2.5, 3.0])
    leap = track([modes_at(p) for p in coarse], coarse)
    assert leap.swaps == (1,)
    # ... and refined through, the branches are recovered as on the fine sweep
    fixed = track([modes_at(p) for p in coarse], coarse, refine=_refiner(modes_at))
    assert fixed.swaps == ()
    assert fixed.refined == (1,)
    on_fine = [int(np.argmin(np.abs(fine - p))) for p in coarse]
    assert_allclose(fixed.eigenvalues, tr.eigenvalues[on_fine], rtol=1e-12)


def test_ambiguous_step_is_flagged_and_resolved_by_refinement() -> None:
    # a sharp veering (coupling 0.05) sampled at its centre: the shape at p = 2 is 45 deg
    # from both neighbours' and the frequencies nearly equal, so the cost cannot decide
    def modes_at(p: float) -> Modes:
        return _two_oscillators(p**2, 0.05, 4.0)

    params = np.array([1.0, 2.0, 3.0])
    sweep = [modes_at(p) for p in params]
    assert track(sweep, params).ambiguous == (0, 1)
    calls: list[tuple[float, float]] = []
    inner = _refiner(modes_at)

    def refine(pa: float, pb: float) -> list[Modes]:
        calls.append((pa, pb))
        return inner(pa, pb)

    tr = track(sweep, params, refine=refine, max_depth=6)
    assert tr.ambiguous == ()
    assert tr.refined == (0, 1)
    assert calls[0] == (1.0, 2.0)
    low = tr.labels.index("a")
    assert np.all(tr.omega[:, low] < tr.omega[:, 1 - low])


def test_modes_alike_at_one_point_are_flagged_but_not_refined() -> None:
    """Two modes with nearly equal shapes (MAC 0.999) and eigenvalues (1 % apart).

    Every step is ambiguous, but the rival is within the margin of the mode at the
    same point too, so no step size separates them: reported, not refined (a rotor's
    collective lag and flap do this over a range of rotor speed).
    """

    def modes_at(p: float) -> Modes:
        s = np.array([-0.1 + (2.0 + 0.1 * p) * 1j, -0.1 + (2.02 + 0.1 * p) * 1j])
        v = np.array([[1.0, 1.0], [0.1, 0.13]], dtype=complex)
        return modes_from_eigenvectors(s, v, dof_names=["a", "b"], weights=[1.0, 1.0])

    params = np.linspace(0.0, 1.0, 5)
    calls: list[tuple[float, float]] = []

    def refine(pa: float, pb: float) -> list[Modes]:
        calls.append((pa, pb))
        return [modes_at(p) for p in np.linspace(pa, pb, 5)[1:-1]]

    tr = track([modes_at(p) for p in params], params, refine=refine)
    assert tr.ambiguous == (0, 1, 2, 3)
    assert (tr.refined, calls) == ((), [])


def test_pair_becoming_two_real_roots_starts_a_track() -> None:
    # m = k = 1: critical damping at c = 2; one pair below, two real roots above
    params = [1.0, 1.5, 2.5]
    sweep = [second_order_modes([[1.0]], [[c]], [[1.0]], ["x"]) for c in params]
    tr = track(sweep, params)
    assert tr.order.shape == (3, 2)
    assert tr.order[0, 1] == -1
    assert np.isnan(tr.eigenvalues[0, 1])
    assert len(tr.tracked(sweep)[2]) == 2


def _coleman_modes(Omega: float) -> Modes:
    """Isotropic four-blade Coleman rotor, light dampers: unstable near coalescence."""
    rotor = replace(isotropic_rotor(4), lag_dampers=(600.0,) * 4, damper_x=2.0e4, damper_y=2.0e4)
    # constant coefficients checked in test_multiblade / test_floquet; psi = 0 here
    MF, CF, KF = to_fixed_frame(*rotating_matrices(rotor, 0.0, Omega), 0.0, Omega, 1, 2)
    names = (*multiblade_names(["zeta"], 4), "x", "y")
    return second_order_modes(MF, CF, KF, names, rotor_speed=Omega)


def test_coleman_coalescence_is_tracked_through_the_instability() -> None:
    """Tracks on a 2 rad/s grid equal a fine (0.01 rad/s) eigenvalue continuation.

    The reference follows each eigenvalue by nearest-neighbour assignment on |s - s'|
    with steps 100x smaller than the frequency separation outside the coalescence and
    no shape information: an independent path. In the band the regressing lag and the
    hub mode coalesce in frequency and one of them goes unstable (sigma < 0).
    """
    fine = np.arange(8.0, 30.0 + 1e-9, 0.01)
    prev = _coleman_modes(fine[0]).eigenvalues
    ref = [prev]
    for om in fine[1:]:
        s = _coleman_modes(om).eigenvalues
        i, j = scipy.optimize.linear_sum_assignment(np.abs(prev[:, None] - s[None, :]))
        prev = s[j[np.argsort(i)]]
        ref.append(prev)
    reference = np.array(ref)

    coarse = np.arange(8.0, 30.0 + 1e-9, 2.0)
    sweep = [_coleman_modes(om) for om in coarse]
    tr = track(sweep, coarse, refine=_refiner(_coleman_modes))
    assert tr.ambiguous == ()
    on_fine = reference[[round((om - 8.0) / 0.01) for om in coarse]]
    for t in range(tr.eigenvalues.shape[1]):
        # every track is one continuous reference curve (round-off of two eigen-solves)
        err = np.min(np.max(np.abs(tr.eigenvalues[:, t, None] - on_fine), axis=0))
        assert err < 1e-9, f"track {t} ({tr.labels[t]}) jumps between modes"
    unstable = np.flatnonzero(np.any(tr.sigma < 0.0, axis=0))
    assert unstable.size == 1, "one mode goes unstable"
    band = coarse[tr.sigma[:, unstable[0]] < 0.0]
    assert np.all(np.diff(band) == 2.0), "and comes back: one contiguous band"


@pytest.mark.parametrize(
    ("call", "match"),
    [
        (lambda: track([]), r"the sweep is empty"),
        (lambda: track([_two_oscillators(1, 0, 4)], [0.0, 1.0]), r"parameters: 2 values"),
        (
            lambda: mac(
                _two_oscillators(1, 0, 4),
                second_order_modes(np.eye(2), np.zeros((2, 2)), np.eye(2), ["a", "c"]),
            ),
            r"different coordinates",
        ),
    ],
    ids=["empty", "parameters", "coordinates"],
)
def test_errors_are_named(call: Callable[[], object], match: str) -> None:
    with pytest.raises(BearinglessError, match=match):
        call()


def test_tracks_are_named_by_their_majority_label_once_each() -> None:
    """Names: the label at the most points; ties by first occurrence; each label once."""
    from types import SimpleNamespace

    from bearingless.sweep.tracking import _names

    def at(*labels: str) -> Any:
        return SimpleNamespace(labels=labels)

    order = np.array([[0, 1, 2]] * 4, dtype=np.intp)
    # track 0: a, b, b, b; track 1: b, a, a, c; track 2: c, c, c, a
    sweep = [at("a", "b", "c"), at("b", "a", "c"), at("b", "a", "c"), at("b", "c", "a")]
    assert _names(order, sweep) == ["b", "a", "c"]  # the first label of track 0 is "a"
    # a tie of counts goes to the track that carries the label first
    sweep = [at("x", "y", "y"), at("x", "y", "y"), at("y", "x", "y"), at("y", "x", "x")]
    # track 2 is "y" at 3 points: it takes "y" first; track 0 then takes "x" (2 points,
    # from point 0), and track 1, whose labels are both taken, is numbered
    assert _names(order, sweep) == ["x", "y (2)", "y"]
    # absent points (-1) do not count
    order = np.array([[0, -1], [0, 1], [0, 1]], dtype=np.intp)
    assert _names(order, [at("p"), at("p", "q"), at("q", "p")]) == ["p", "q"]


def test_order_test_on_floats_agrees_with_numpy() -> None:
    """The common case of ``_swapped`` on Python floats: numpy's test, case by case.

    Stable sort of the frequencies of ``a`` and strictly increasing frequencies of the
    assigned modes of ``b``, with ties, signed zeros and unassigned modes (seeded);
    with a NaN frequency the float test answers False, and ``_swapped`` asks numpy.
    """
    from bearingless.sweep.tracking import _order_kept

    rng = np.random.default_rng(15)
    values = np.array([-0.0, 0.0, 1.0, 2.0, 2.0, 3.5, np.nextafter(2.0, 3.0)])
    for _ in range(2000):
        n = int(rng.integers(1, 7))
        om_a, om_b = rng.choice(values, n), rng.choice(values, n)
        target = rng.permutation(n)
        target[rng.random(n) < 0.2] = -1
        rows = np.flatnonzero(target >= 0)
        order = np.argsort(om_a[rows], kind="stable")
        expected = bool(np.all(np.diff(om_b[target[rows]][order]) > 0.0))
        assert _order_kept(om_a.tolist(), om_b.tolist(), target.tolist()) == expected
    assert not _order_kept([1.0, float("nan")], [1.0, 2.0], [0, 1])
