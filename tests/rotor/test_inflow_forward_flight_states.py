"""Inflow states in forward flight (issue #17): hub fixed and air resonance.

Oracles:

* the hover analyses with the same inflow model (constant coefficients, QZ or static
  condensation): mu -> 0 reproduces them to 1e-8 of max |s|, hub fixed and coupled;
* the hover gains of :class:`bearingless.rotor.InflowModel` for the forward-flight gains
  at mu = 0, and Pitt and Peters' quasi-static response to a uniform loading;
* a second method for the quasi-static limit: "dynamic" with zero apparent mass (Hill
  with algebraic states, QZ) equals "quasi_static" (static condensation at every
  azimuth), hub fixed and in air resonance, and the condensation commutes with the
  multiblade transform;
* the transition matrix (DOP853) of the rotating-frame system with the inflow states in
  first-order form against Hill's method in multiblade coordinates (mu = 0.2).
"""

from __future__ import annotations

from types import SimpleNamespace

import numpy as np
import pytest
from numpy.testing import assert_allclose
from numpy.typing import NDArray

from bearingless.analysis import analyze
from bearingless.config import load_config
from bearingless.coupled import (
    RotorBodyModel,
    coupled_modes,
    fixed_frame_observer,
    forward_flight_air_resonance,
    multiblade_names,
    to_fixed_frame,
    trim_target,
)
from bearingless.coupled.forward_flight import forward_flight_inflow_gain, orbit_inflow_systems
from bearingless.hub_fixed import (
    RotorModel,
    forward_flight_collective_gain,
    periodic_inflow_systems,
    solve_equilibrium,
    solve_periodic_equilibrium,
)
from bearingless.linear import floquet_first_order, mixed_order_form
from bearingless.rotor import BLADE_DOFS, InflowModel, pitt_peters_forward_flight
from oracles_forward_flight import trigonometric_interpolant

KINDS = ["dynamic", "quasi_static"]


def _inflow(kind: str) -> str:
    return f'aero.inflow="{kind}"'


def _same_spectrum(ours: NDArray[np.complex128], ref: NDArray[np.complex128], tol: float) -> None:
    assert ours.size == ref.size
    scale = float(np.abs(ref).max())
    for s in ref:
        assert np.min(np.abs(ours - s)) < tol * scale
    for s in ours:
        assert np.min(np.abs(ref - s)) < tol * scale


@pytest.mark.parametrize("kind", KINDS)
def test_hub_fixed_small_advance_ratio_reproduces_the_hover_inflow_modes(kind: str) -> None:
    """At mu = 1e-6 Hill with nu_0 gives the hover eigenvalues with nu_0 to 1e-8 of max |s|.

    The exponents are even in mu, so the difference is O(mu^2) plus Hill's tolerance
    (1e-9 with the state: measured 9.5e-10 "dynamic", 3e-13 "quasi_static"). The hover
    reference is constant-coefficient QZ (dynamic) or condensation (quasi-static).
    """
    hover = analyze(load_config("nominal", [_inflow(kind)]))
    ours = analyze(load_config("nominal", [_inflow(kind), "flight.advance_ratio=1e-6"]))
    assert ours.method == "floquet"
    _same_spectrum(ours.modes.eigenvalues, hover.modes.eigenvalues, 1e-8)
    assert sorted(ours.modes.labels) == sorted(hover.modes.labels)
    assert any("inflow in forward flight" in note for note in ours.notes)


@pytest.mark.parametrize("kind", KINDS)
def test_air_resonance_small_advance_ratio_reproduces_the_hover_inflow_modes(kind: str) -> None:
    """At mu = 1e-6 (IIA) the hover multiblade eigenvalues with nu_0, nu_c, nu_s, 1e-8.

    Measured 5.3e-10 ("dynamic") and 2.3e-13 ("quasi_static") of max |s|: the skewed
    wake's coupling of nu_0 with nu_c is O(mu), its effect O(mu^2).
    """
    cfg0 = load_config("air-resonance-IIA", [_inflow(kind)])
    model0 = RotorBodyModel.from_config(cfg0)
    _, hover, _ = coupled_modes(model0, solve_equilibrium(model0.rotor, trim_target(cfg0)))
    res = analyze(load_config("air-resonance-IIA", [_inflow(kind), "flight.advance_ratio=1e-6"]))
    _same_spectrum(res.modes.eigenvalues, hover.eigenvalues, 1e-8)
    assert sorted(res.modes.labels) == sorted(hover.labels)
    j = hover.labels.index("regressing lag")
    k = int(np.argmin(np.abs(res.modes.eigenvalues - hover.eigenvalues[j])))
    assert res.modes.labels[k] == "regressing lag"


def test_forward_flight_gains_at_zero_advance_ratio_are_the_hover_gains() -> None:
    """2V and V L^-1 at mu = 0 against InflowModel.gain (4 lambda, lambda, lambda), 1e-14.

    At mu = 0.2 the skewed wake couples nu_0 and nu_c only, and the hub-fixed gain is the
    inverse of the quasi-static nu_0 response to a uniform loading, L_00/V (Pitt-Peters).
    """
    cfg = load_config("air-resonance-IIA", [_inflow("dynamic")])
    model = RotorBodyModel.from_config(cfg)
    lam = solve_equilibrium(model.rotor, trim_target(cfg)).inflow_ratio
    hover = SimpleNamespace(advance_ratio=0.0, inflow_ratio=lam, induced_inflow_ratio=lam)
    hover_gain = model.inflow.gain(lam)
    gain = forward_flight_inflow_gain(model, hover)  # type: ignore[arg-type]
    assert_allclose(gain, np.diag(hover_gain), rtol=0, atol=1e-14)
    g0 = forward_flight_collective_gain(hover, model.inflow)  # type: ignore[arg-type]
    assert_allclose(g0, hover_gain[0], rtol=1e-14)

    cfg = load_config("air-resonance-IIA", [_inflow("dynamic"), "flight.advance_ratio=0.2"])
    model = RotorBodyModel.from_config(cfg)
    orbit = solve_periodic_equilibrium(model.rotor)
    gain = forward_flight_inflow_gain(model, orbit)
    assert abs(gain[0, 1]) > 0.01 * abs(gain[0, 0])
    assert gain[0, 2] == gain[2, 0] == gain[1, 2] == gain[2, 1] == 0.0
    _, L, V = pitt_peters_forward_flight(
        orbit.advance_ratio, orbit.inflow_ratio, orbit.induced_inflow_ratio
    )
    nu = np.linalg.solve(gain, [1.0, 0.0, 0.0])  # quasi-static response to C_T = 1
    assert_allclose(nu, L[:, 0] / V, rtol=1e-13)
    g0 = forward_flight_collective_gain(orbit, model.inflow)
    assert_allclose(1.0 / g0, nu[0], rtol=1e-13)


def test_hub_fixed_quasi_static_is_the_condensed_dynamic_system() -> None:
    """At mu = 0.2 each azimuth's quasi-static system is the dynamic one condensed.

    An independent elimination: K' = K_ss - K_sn K_ss^-1 ... written out here with the
    scalar nu_0 row (1e-12 of the largest entry); the dynamic nu_0 row has the apparent
    mass S R M_0 / Omega as its rate.
    """
    cfg_d = load_config("nominal", [_inflow("dynamic"), "flight.advance_ratio=0.2"])
    cfg_q = load_config("nominal", [_inflow("quasi_static"), "flight.advance_ratio=0.2"])
    rotor = RotorModel.from_config(cfg_d)
    orbit = solve_periodic_equilibrium(rotor)
    psi = np.array([0.3, 2.0])
    inflow_d = InflowModel.from_config(cfg_d, rotor.blade.radius, rotor.blade.rotor_speed)
    inflow_q = InflowModel.from_config(cfg_q, rotor.blade.radius, rotor.blade.rotor_speed)
    dyn = periodic_inflow_systems(rotor, orbit, psi, inflow_d)
    qs = periodic_inflow_systems(rotor, orbit, psi, inflow_q)
    for d, q in zip(dyn, qs, strict=True):
        assert d.dofs[-1] == "nu_0"
        assert q.dofs == BLADE_DOFS
        assert_allclose(
            d.C[6, 6], inflow_d.load_scale * inflow_d.apparent_mass[0] / rotor.blade.rotor_speed
        )
        k_nn = d.K[6, 6]
        K = d.K[:6, :6] - np.outer(d.K[:6, 6], d.K[6, :6]) / k_nn
        C = d.C[:6, :6] - np.outer(d.K[:6, 6], d.C[6, :6]) / k_nn
        assert_allclose(q.K, K, rtol=0, atol=1e-12 * np.abs(K).max())
        assert_allclose(q.C, C, rtol=0, atol=1e-12 * np.abs(C).max())
        assert_allclose(q.M, d.M[:6, :6], rtol=0, atol=0)


def test_hub_fixed_dynamic_without_apparent_mass_is_quasi_static_and_one_real_inflow_exponent() -> (
    None
):
    """At mu = 0.2 seven exponents, one real labelled "inflow"; M = 0 gives quasi-static.

    Two methods, as in hover (tests/rotor/test_inflow.py): Hill with nu_0 a first-order
    coordinate without rate (its infinite eigenvalues dropped) against Hill on the system
    condensed at every azimuth, 1e-8 of max |s| (measured 6.7e-10). A small apparent mass
    (1e-3) puts the inflow pole at -Omega 2V/M_0 ~ 1e4 1/s, where Hill's families do not
    settle; the limit is taken at M = 0.
    """
    on = ["flight.advance_ratio=0.2"]
    qs = analyze(load_config("nominal", [_inflow("quasi_static"), *on]))
    dyn = analyze(load_config("nominal", [_inflow("dynamic"), *on]))
    dyn0 = analyze(load_config("nominal", [_inflow("dynamic"), "aero.apparent_mass=0.0", *on]))
    frozen = analyze(load_config("nominal", on))
    assert len(frozen.modes) == len(qs.modes) == len(dyn0.modes) == 6
    assert len(dyn.modes) == 7
    inflow = [j for j, lab in enumerate(dyn.modes.labels) if lab == "inflow"]
    assert len(inflow) == 1
    assert dyn.modes.omega[inflow[0]] == 0.0
    assert list(dyn0.modes.labels) == list(qs.modes.labels)
    _same_spectrum(dyn0.modes.eigenvalues, qs.modes.eigenvalues, 1e-8)
    flap = list(dyn.modes.labels).index("flap")
    flap_qs = list(qs.modes.labels).index("flap")
    assert abs(dyn.modes.sigma[flap] - qs.modes.sigma[flap_qs]) > 0.05 * qs.modes.sigma[flap_qs]


def test_air_resonance_dynamic_has_three_inflow_exponents() -> None:
    """IIA at mu = 0.2: the inflow exponents (a real one and a pair), labelled inflow.

    Quasi-static has none and two fewer modes than dynamic. (The limit of a vanishing
    apparent mass: test_air_resonance_dynamic_without_apparent_mass_is_quasi_static.)
    """
    on = ["flight.advance_ratio=0.2"]
    qs = analyze(load_config("air-resonance-IIA", [_inflow("quasi_static"), *on]))
    dyn = analyze(load_config("air-resonance-IIA", [_inflow("dynamic"), *on]))
    inflow = [j for j, lab in enumerate(dyn.modes.labels) if lab.startswith("inflow")]
    # the three states' exponents and the body-pitch divergence (s = +0.448 1/s), whose
    # kinetic energy is mostly the air's (docs/validation.md)
    assert sum(1 if dyn.modes.omega[j] == 0.0 else 2 for j in inflow) == 4
    assert sum(dyn.modes.sigma[j] < 0.0 for j in inflow) == 1
    assert not any(lab.startswith("inflow") for lab in qs.modes.labels)
    assert len(dyn.modes) == len(qs.modes) + 2


@pytest.mark.slow
def test_air_resonance_hill_with_inflow_equals_the_transition_matrix() -> None:
    """Three blades at mu = 0.2 with dynamic inflow: Hill against the transition matrix.

    The rotating-frame system with nu_0, nu_c, nu_s (all blades individually, no
    multiblade transform) sampled at 129 azimuths and interpolated by its trigonometric
    polynomial, in first-order form x' = E^-1 A x (mixed_order_form, E nonsingular with
    apparent mass), its transition matrix by DOP853 (rtol 1e-11), against Hill's method
    in multiblade coordinates (singular leading matrix, QZ): the damping of every
    exponent to 1e-6 of the largest |s|, as for frozen inflow
    (tests/coupled/test_air_resonance_forward_flight.py; same softened flexbeam).
    """
    cfg = load_config(
        "air-resonance-IIA",
        [
            "flight.advance_ratio=0.2",
            "rotor.blades=3",
            "flexbeam.axial_stiffness=2e7",
            _inflow("dynamic"),
        ],
    )
    model = RotorBodyModel.from_config(cfg)
    res = forward_flight_air_resonance(model)
    Omega = model.rotor.blade.rotor_speed
    n = 129
    psis = 2.0 * np.pi * np.arange(n) / n
    rotating = orbit_inflow_systems(model, res.orbit, psis, torque=res.torque)
    interpolant = trigonometric_interpolant(np.array([np.stack(rotating(p)) for p in psis]), Omega)
    first = [model.dofs.index(name) for name in model.inflow_dofs]

    def state(t: float) -> NDArray[np.float64]:
        M, C, K = interpolant(t)
        A, E, _ = mixed_order_form(M, C, K, first)
        out: NDArray[np.float64] = np.linalg.solve(E, A)
        return out

    _, _, disp = mixed_order_form(*rotating(0.0), first)
    dofs = multiblade_names(BLADE_DOFS, model.b) + model.body.dofs + model.inflow_dofs
    tm = floquet_first_order(
        state,
        2 * np.pi / Omega,
        displacement=disp,
        dof_names=dofs,
        weights=np.ones(len(dofs)),
        observe=fixed_frame_observer(model.b, 6, model.n_fixed, Omega),
        n_samples=64,
    )
    scale = float(np.abs(res.hill.exponents).max())
    ref = np.sort(res.hill.modes.sigma)
    ours = np.sort(tm.modes.sigma)
    assert ref.size == ours.size
    assert_allclose(ours, ref, rtol=0, atol=1e-6 * scale)


def _condense_by_hand(
    M: NDArray[np.float64], C: NDArray[np.float64], K: NDArray[np.float64]
) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
    """Eliminate the last three (algebraic) rows: K_xx - K_xn K_nn^-1 K_nx, C likewise."""
    x, n = slice(0, -3), slice(-3, None)
    G = np.linalg.solve(K[n, n], np.hstack([K[n, x], C[n, x]]))
    m = K.shape[0] - 3
    return C[x, x] - K[x, n] @ G[:, m:], K[x, x] - K[x, n] @ G[:, :m]


def test_air_resonance_zero_apparent_mass_condensation_commutes_with_the_multiblade_transform() -> (
    None
):
    """IIA at mu = 0.2: "dynamic" with M = 0 is the quasi-static system, condensed anywhere.

    At two azimuths the two models' rotating-frame systems are the same matrices (the nu
    rows have no rate: C_nn = 0, M_n = 0, and the other rows see nu through K only), and
    condensing the states by hand before the multiblade transform equals condensing after
    it (nu is not transformed; its rows are algebraic, so the elimination is pointwise in
    psi and the transform's derivative terms act on the blade coordinates only): 1e-12 of
    the largest entry (round-off of the solves).
    """
    on = ["flight.advance_ratio=0.2"]
    cfg_q = load_config("air-resonance-IIA", [_inflow("quasi_static"), *on])
    cfg_0 = load_config("air-resonance-IIA", [_inflow("dynamic"), "aero.apparent_mass=0.0", *on])
    model_q, model_0 = RotorBodyModel.from_config(cfg_q), RotorBodyModel.from_config(cfg_0)
    res = forward_flight_air_resonance(model_q)
    psis = [0.3, 2.0]
    sys_q = orbit_inflow_systems(model_q, res.orbit, psis, torque=res.torque)
    sys_0 = orbit_inflow_systems(model_0, res.orbit, psis, torque=res.torque)
    Omega = model_q.rotor.blade.rotor_speed
    nq, nb = len(BLADE_DOFS), model_q.n_fixed
    for psi in psis:
        M, C, K = sys_0(psi)
        for a, b in zip(sys_q(psi), (M, C, K), strict=True):
            assert_allclose(a, b, rtol=0, atol=0)
        assert not M[-3:].any()
        assert not M[:, -3:].any()
        assert not C[:, -3:].any()
        Cr, Kr = _condense_by_hand(M, C, K)
        before = to_fixed_frame(M[:-3, :-3], Cr, Kr, psi, Omega, nq, nb - 3)
        after = to_fixed_frame(M, C, K, psi, Omega, nq, nb)
        Ca, Ka = _condense_by_hand(*after)
        assert_allclose(after[0][:-3, :-3], before[0], rtol=0, atol=1e-12 * np.abs(before[0]).max())
        assert_allclose(Ca, before[1], rtol=0, atol=1e-12 * np.abs(before[1]).max())
        assert_allclose(Ka, before[2], rtol=0, atol=1e-12 * np.abs(before[2]).max())


def test_air_resonance_dynamic_without_apparent_mass_is_quasi_static() -> None:
    """IIA at mu = 0.2: Hill with the algebraic states (QZ) against condensation, 1e-8.

    Measured 9.0e-11 of max |s| (Hill's tolerance with the states is 1e-9), and every
    mode has the same name. The leftover body-pitch pair s = -4.16 + 6.01i, "body pitch
    2" condensed, used to go to the massless inflow states ("inflow"), and a comparison
    that dropped the "inflow" modes then read 1.6e-3 of max |s| (the number of the #17
    report): a naming artefact, now gone (``linear.assign_motions``: a leftover mode is
    the states' only when they hold more of its energy than any other motion).
    """
    on = ["flight.advance_ratio=0.2"]
    qs = analyze(load_config("air-resonance-IIA", [_inflow("quasi_static"), *on]))
    dyn0 = analyze(
        load_config("air-resonance-IIA", [_inflow("dynamic"), "aero.apparent_mass=0.0", *on])
    )
    assert len(dyn0.modes) == len(qs.modes)
    _same_spectrum(dyn0.modes.eigenvalues, qs.modes.eigenvalues, 1e-8)
    for s, label in zip(qs.modes.eigenvalues, qs.modes.labels, strict=True):
        j = int(np.argmin(np.abs(dyn0.modes.eigenvalues - s)))
        assert dyn0.modes.labels[j] == label, (s, label, dyn0.modes.labels[j])
