"""Air resonance in forward flight (issue #17): periodic trim and Floquet analysis.

Oracles: the hover multiblade eigenvalues (``mu -> 0``, the constant-coefficient
analysis of ``bearingless.coupled.coupled_modes``); the transition-matrix Floquet
analysis of the rotating-frame system (all blades individually, no multiblade
transform); Hill's method on the rotating-frame system (the multiblade transform is a
change of coordinates: the exponents agree modulo ``i Omega k``); the hub-fixed periodic
linearization of the other engineer's code for the blade rows; the flight hub motion
of ``flight_hub`` for the kinematics; the trim rows recomputed from the blade loads;
the JSON Schema.
"""

from __future__ import annotations

import json

import jsonschema
import numpy as np
import pytest
from numpy.testing import assert_allclose

from bearingless.analysis import analyze
from bearingless.cli.main import main
from bearingless.config import load_config
from bearingless.coupled import (
    RotorBodyModel,
    coupled_modes,
    fixed_frame_observer,
    forward_flight_air_resonance,
    multiblade_names,
    orbit_rotating_frame_systems,
    solve_air_resonance_trim,
    trim_target,
)
from bearingless.coupled.forward_flight import _flight_hub_motion, _flight_vectors
from bearingless.frames import cross
from bearingless.hub_fixed import (
    blade_loads,
    flight_hub,
    periodic_linearization,
    solve_equilibrium,
)
from bearingless.io import json_schema
from bearingless.linear import floquet_hill, floquet_second_order
from bearingless.rotor import BLADE_DOFS
from oracles_forward_flight import trigonometric_interpolant

#: a second air-resonance configuration: case III(T) (pitch link, trailing edge) on the
#: IIA body, below the nominal rotor speed
PITCH_LINK = ("case-III-T", ["analysis.case=air_resonance", "rotor.speed_ratio=0.8"])
IIA = ("air-resonance-IIA", [])


def _config(which: tuple[str, list[str]], extra: list[str]):
    name, overrides = which
    return load_config(name, [*overrides, *extra])


@pytest.mark.parametrize("which", [IIA, PITCH_LINK], ids=["IIA", "III(T)"])
def test_small_advance_ratio_reproduces_the_hover_multiblade_eigenvalues(which) -> None:
    """At mu = 1e-6 the forward-flight code gives the hover eigenvalues to 1e-8 of max |s|.

    The exponents are even in mu (mu -> -mu is the mirror image of the flight), so the
    difference is O(mu^2) = 1e-12 plus the trim's and Hill's tolerances (1e-10).
    """
    cfg0 = _config(which, [])
    model0 = RotorBodyModel.from_config(cfg0)
    eq = solve_equilibrium(model0.rotor, trim_target(cfg0))
    _, hover, _ = coupled_modes(model0, eq)
    res = analyze(_config(which, ["flight.advance_ratio=1e-6"]))
    assert res.method == "floquet"
    assert res.flight is not None
    ref = hover.eigenvalues
    ours = res.modes.eigenvalues
    assert ours.size == ref.size
    scale = float(np.abs(ref).max())
    for s in ref:
        assert np.min(np.abs(ours - s)) < 1e-8 * scale
    for s in ours:
        assert np.min(np.abs(ref - s)) < 1e-8 * scale
    # the names follow: the regressing lag of hover is the regressing lag here
    j = hover.labels.index("regressing lag")
    k = int(np.argmin(np.abs(ours - ref[j])))
    assert res.modes.labels[k] == "regressing lag"


@pytest.fixture(scope="module")
def three_blades():
    """IIA with three blades and a softer flexbeam in extension at mu = 0.2.

    The softer flexbeam (EA = 2e7 N) keeps the transition-matrix integration short.
    """
    cfg = load_config(
        "air-resonance-IIA",
        ["flight.advance_ratio=0.2", "rotor.blades=3", "flexbeam.axial_stiffness=2e7"],
    )
    model = RotorBodyModel.from_config(cfg)
    return model, forward_flight_air_resonance(model)


@pytest.mark.slow
def test_hill_equals_the_transition_matrix_of_the_rotating_frame_system(three_blades) -> None:
    """Hill in multiblade coordinates against the rotating-frame transition matrix.

    The rotating-frame system of the three blades (no multiblade transform), sampled
    at 129 azimuths (43 per blade spacing, so every blade sits on a sample) and
    interpolated by its trigonometric polynomial (the coefficients of the last eight
    harmonics below 1e-6 of the largest: the interpolant is converged to that),
    integrated by DOP853 at rtol 1e-11 (bearingless.linear.floquet). The damping of
    every exponent agrees to 1e-6 of the largest |s| (measured 1.5e-8; Hill's
    tolerance 1e-10, the interpolant's tail 1e-7).
    """
    model, res = three_blades
    Omega = model.rotor.blade.rotor_speed
    n = 129
    psis = 2.0 * np.pi * np.arange(n) / n
    rotating = orbit_rotating_frame_systems(model, res.orbit, psis, torque=res.torque)
    interpolant = trigonometric_interpolant(np.array([np.stack(rotating(p)) for p in psis]), Omega)

    def system(t: float):
        out = interpolant(t)
        return out[0], out[1], out[2]

    nb = len(model.body.dofs)
    dofs = multiblade_names(BLADE_DOFS, model.b) + model.body.dofs
    tm = floquet_second_order(
        system,
        2 * np.pi / Omega,
        dofs,
        observe=fixed_frame_observer(model.b, 6, nb, Omega),
        n_samples=64,
    )
    scale = float(np.abs(res.hill.exponents).max())
    ref = np.sort(res.hill.modes.sigma)
    ours = np.sort(tm.modes.sigma)
    assert ref.size == ours.size
    assert_allclose(ours, ref, rtol=0, atol=1e-6 * scale)


def _family_distance(s: complex, others: np.ndarray, Omega: float) -> float:
    """Distance of s to the nearest member of the families others + i k Omega (and conj)."""
    best = np.inf
    for ys in (others, others.conj()):
        d = ys - s
        d_imag = np.abs(np.mod(d.imag + 0.5 * Omega, Omega) - 0.5 * Omega)
        best = min(best, float(np.min(np.hypot(d.real, d_imag))))
    return best


def test_multiblade_exponents_equal_the_rotating_frame_exponents(three_blades) -> None:
    """Identical blades: the multiblade transform leaves the exponents (mod i Omega k).

    Hill's method on the rotating-frame system of the three blades, no transform
    (unit weights), against the multiblade analysis: every exponent of each within
    1e-7 of max |s| of a member of the other's families (measured 4.5e-9; both Hill
    runs settle to 1e-10, the rotating frame needs more harmonics, 9 against 5).
    """
    model, res = three_blades
    Omega = model.rotor.blade.rotor_speed
    rotating = orbit_rotating_frame_systems(model, res.orbit, torque=res.torque)
    direct = floquet_hill(
        rotating,
        Omega,
        model.dofs,
        weights=np.ones(len(model.dofs)),
        rtol=1e-10,
        max_harmonics=25,
    )
    a, b = res.hill.exponents, direct.exponents
    assert a.size == b.size
    scale = float(np.abs(a).max())
    assert max(_family_distance(s, b, Omega) for s in a) < 1e-7 * scale
    assert max(_family_distance(s, a, Omega) for s in b) < 1e-7 * scale


def test_blade_rows_are_the_hub_fixed_periodic_linearization(three_blades) -> None:
    """Each blade's own block is the hub-fixed blade's linearization at its azimuth.

    :func:`bearingless.hub_fixed.periodic_linearization` (another implementation: its
    own orbit interpolant, flexbeam solves and complex-step batch) at psi_k = psi +
    2 pi (k - 1)/b: the same exact derivatives, to 1e-9 of each matrix's largest entry
    (the flexbeam solves' tolerances).
    """
    model, res = three_blades
    psi = 0.7
    M, C, K = orbit_rotating_frame_systems(model, res.orbit, [psi], torque=res.torque)(psi)
    b = model.b
    systems = periodic_linearization(model.rotor, res.orbit, psi + 2.0 * np.pi * np.arange(b) / b)
    for k, ref in enumerate(systems):
        rows = slice(6 * k, 6 * k + 6)
        for ours, theirs in ((M, ref.M), (C, ref.C), (K, ref.K)):
            scale = np.abs(theirs).max()
            assert_allclose(ours[rows, rows], theirs, rtol=0, atol=1e-9 * scale)
        # no blade couples to another but through the body
        other = slice(6 * ((k + 1) % b), 6 * ((k + 1) % b) + 6)
        assert not K[rows, other].any()


def test_flight_hub_motion_at_rest_is_flight_hub_and_rotates_with_the_body() -> None:
    """At z = 0 the hub motion is flight_hub at psi_k; a body pitch tilts the free stream.

    A body pitched by Phi_y (C = R2(Phi_y)) sees the flight velocity and gravity of the
    trim frame rotated into its axes, R2(Phi_y)^T v_0 and R2^T g_0 (Eq. 16.21): round-off.
    """
    cfg = load_config("air-resonance-IIA", ["flight.advance_ratio=0.3", "flight.shaft_angle=0.05"])
    model = RotorBodyModel.from_config(cfg)
    orbit, _ = solve_air_resonance_trim(model)
    v0, g0 = _flight_vectors(model, orbit)
    psi = np.array([0.0, 0.4, 2.0, 4.5])
    z = np.zeros((psi.size, 4))
    _, hub, _, _ = _flight_hub_motion(model, psi, z, z, z, v0, g0)
    ref = flight_hub(model.rotor, 0.3, 0.05, psi)
    assert_allclose(hub.velocity, ref.velocity, rtol=0, atol=1e-12 * np.abs(ref.velocity).max())
    assert_allclose(hub.gravity, ref.gravity, rtol=0, atol=1e-14 * 9.81)
    # a body pitch Phi_y: C = R2(Phi_y), the body-frame velocity R2^T v0
    phi = 0.1
    zp = z.copy()
    zp[:, 3] = phi
    _, hub_p, _, _ = _flight_hub_motion(model, np.zeros(psi.size), zp, z, z, v0, g0)
    c, s = np.cos(phi), np.sin(phi)
    R2t = np.array([[c, 0.0, -s], [0.0, 1.0, 0.0], [s, 0.0, c]])
    assert_allclose(hub_p.velocity[0], R2t @ v0, rtol=0, atol=1e-12 * np.linalg.norm(v0))
    assert_allclose(hub_p.gravity[0], R2t @ g0, rtol=0, atol=1e-14 * 9.81)


@pytest.mark.parametrize("mu", [0.1, 0.25])
def test_trim_mean_thrust_is_the_weight_and_mean_hub_moments_vanish(mu: float) -> None:
    """Recomputed from the blade loads at the orbit's azimuths, not read from the solver.

    Thrust: b times the mean of a blade's aerodynamic force along n3, to 1e-9 of the
    weight (THRUST_TOLERANCE 1e-10 plus the periodic
    solve's residual). Hub roll and pitch moments of b blades about the hub center in
    the nonrotating axes, to 1e-8 of weight times radius (solver.tolerance 1e-10 on
    rows scaled by m R Omega^2 R b).
    """
    cfg = load_config("air-resonance-IIA", [f"flight.advance_ratio={mu}"])
    model = RotorBodyModel.from_config(cfg)
    orbit, _ = solve_air_resonance_trim(model)
    weight = trim_target(cfg).value
    rotor = model.rotor
    Omega = rotor.blade.rotor_speed
    psi = orbit.azimuths
    D = _derivative(psi.size)
    q = orbit.q
    loads = blade_loads(
        rotor,
        q,
        Omega * (D @ q),
        Omega**2 * (D @ (D @ q)),
        orbit.control_inputs(psi),
        orbit.induced_inflow_ratio,
        flight_hub(rotor, orbit.advance_ratio, orbit.shaft_angle, psi),
    )
    b = model.b
    thrust = b * float(np.mean(loads.aero_force[:, 2]))
    assert abs(thrust - weight) < 1e-9 * weight
    # the hub-fixed solver's zero_moment: the blade-side loads at the flexbeam tip (the
    # flexbeam's root moment) about the hub center; the pitch-control system's and lag
    # damper's own loads on the hub are not trimmed (docs/theory.md 16.6)
    M_O = loads.moment + cross(loads.pose.tip, loads.force)
    roll = b * np.mean(M_O[:, 0] * np.cos(psi) - M_O[:, 1] * np.sin(psi))
    pitch = b * np.mean(M_O[:, 0] * np.sin(psi) + M_O[:, 1] * np.cos(psi))
    scale = weight * rotor.blade.radius
    assert abs(roll) < 1e-8 * scale
    assert abs(pitch) < 1e-8 * scale
    # and the trim is a real one: the cyclic is not zero, the moments were not trivially 0
    assert abs(orbit.cyclic[1]) > 1e-3


def _derivative(n: int) -> np.ndarray:
    """Return the Fourier differentiation matrix of n odd azimuths (its closed form)."""
    k = np.arange(n)
    d = k[:, None] - k[None, :]
    with np.errstate(divide="ignore"):
        D = 0.5 * (-1.0) ** d / np.sin(d * np.pi / n)
    D[d == 0] = 0.0
    return D


def test_cli_prints_the_modes_and_its_json_validates(capsys: pytest.CaptureFixture) -> None:
    args = ["analyze", "air-resonance-IIA", "--set", "flight.advance_ratio=0.15"]
    assert main(args) == 0
    out = capsys.readouterr().out
    assert "forward flight: mu = 0.15" in out
    assert "regressing lag" in out
    assert "Hill's method" in out
    assert main([*args, "--json"]) == 0
    doc = json.loads(capsys.readouterr().out)
    jsonschema.Draft202012Validator(json_schema("analyze")).validate(doc)
    assert doc["method"] == "floquet"
    assert doc["frame"] == "fixed"
    assert doc["flight"]["advance_ratio"] == 0.15
    assert abs(doc["flight"]["thrust"] - trim_target(load_config("air-resonance-IIA")).value) < 1e-5
    labels = [m["label"] for m in doc["modes"]]
    assert "regressing lag" in labels


def test_dissimilar_blades_in_forward_flight_are_a_config_error(
    capsys: pytest.CaptureFixture,
) -> None:
    args = ["analyze", "air-resonance-IIA", "--set", "flight.advance_ratio=0.1"]
    assert main([*args, "--set", "lag_damper.inoperative=[2]"]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1
    assert "lag_damper.inoperative" in err[0]
    assert "Traceback" not in err[0]
