"""Hill's method from the previous truncation's representatives (#17, speed).

From ``H = 3`` on, :func:`bearingless.linear.floquet_hill` refines each representative
of the truncation before by inverse iteration on the new Hill matrices
(:func:`bearingless.linear.hill._refined_representatives`) instead of solving the whole
eigenproblem, and falls back to it when a check fails; the Galerkin products grow with
``H`` (:class:`bearingless.linear.hill._Galerkin`). Checked against the whole
eigen-solution, the whole Galerkin products, the transition matrix, and on a system of
two identical (degenerate) oscillators, where the refinement must give way.
"""

from __future__ import annotations

from collections.abc import Callable

import numpy as np
import pytest
import scipy.integrate
from numpy.testing import assert_allclose

import bearingless.linear.hill as hill
from bearingless.linear import floquet_hill

OMEGA = 3.0  # rotor speed [rad/s]
System = Callable[[float], tuple[np.ndarray, np.ndarray, np.ndarray]]


def _system(seed: int) -> System:
    """Return a damped three-dof system with 1/rev and 2/rev terms (seeded)."""
    rng = np.random.default_rng(seed)
    A, B, E = (0.1 * rng.standard_normal((3, 3)) for _ in range(3))
    k = np.array([4.0, 30.0, 90.0])  # frequencies 2, 5.5, 9.5 rad/s: 0.7 to 3.2/rev

    def system(psi: float) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        M = np.eye(3) + 0.5 * (A + A.T) * np.cos(psi)
        C = 0.2 * np.eye(3) + E * np.sin(2 * psi)
        K = np.diag(k) + 5.0 * (B + B.T) * np.sin(psi) + 3.0 * B * np.cos(2 * psi)
        return M, C, K

    return system


def _samples(system: System) -> np.ndarray:
    psis = 2 * np.pi * np.arange(64) / 64
    return np.array([np.stack(system(p)) for p in psis])


def test_galerkin_products_grown_equal_the_whole_ones() -> None:
    # each entry is the same sum over the 64 azimuths: bit for bit
    rng = np.random.default_rng(7)
    samples = rng.standard_normal((64, 3, 4, 4))
    psi = 2 * np.pi * np.arange(64) / 64
    for step in (1, 2):
        galerkin = hill._Galerkin(samples, step)
        for H in (1, 3, 5, 7, 9):
            basis = [np.ones(64)]
            for m in range(step, H + 1, step):
                basis += [np.cos(m * psi), np.sin(m * psi)]
            Phi = np.array(basis)
            whole = np.einsum("aq,qxij,bq->xaibj", Phi, samples, Phi) / 64
            whole /= np.where(np.arange(Phi.shape[0]) == 0, 1.0, 0.5)[None, :, None, None, None]
            assert np.array_equal(galerkin.products(H), whole), f"step {step}, H = {H}"


@pytest.mark.parametrize("seed", [0, 1, 2])
def test_refined_representatives_equal_the_whole_eigen_solution(seed: int) -> None:
    samples = _samples(_system(seed))
    w = np.ones(3)
    galerkin = hill._Galerkin(samples, 1)
    previous = hill._hill_representatives(hill._hill_pencil(galerkin, OMEGA, 1), OMEGA, 1, w)
    for H in (3, 5, 7):
        pencil = hill._hill_pencil(galerkin, OMEGA, H)
        whole = hill._hill_representatives(pencil, OMEGA, H, w)
        refined = hill._refined_representatives(pencil, OMEGA, H, w, 1, previous)
        assert refined is not None, f"H = {H}: a check failed"
        scale = np.max(np.abs(whole.s))
        # the same eigenvalues of the same matrices, two algorithms: round-off
        assert_allclose(refined.s, whole.s, rtol=0, atol=1e-12 * scale, err_msg=f"H = {H}")
        assert_allclose(refined.share, whole.share, rtol=0, atol=1e-10, err_msg=f"H = {H}")
        # harmonic-0 parts equal up to a complex factor (eigenvector scaling)
        for a, b in zip(refined.v.T, whole.v.T, strict=True):
            c = np.vdot(b, a) / np.vdot(b, b)
            assert_allclose(a, c * b, atol=1e-10 * np.linalg.norm(a))
        previous = refined


@pytest.mark.parametrize("seed", [0, 1, 2])
def test_floquet_hill_equals_the_whole_eigen_solution(
    seed: int, monkeypatch: pytest.MonkeyPatch
) -> None:
    system = _system(seed)
    names = ["x", "y", "z"]
    refined = floquet_hill(system, OMEGA, names, weights=np.ones(3), rtol=1e-10)
    monkeypatch.setattr(hill, "_refined_representatives", lambda *args: None)
    whole = floquet_hill(system, OMEGA, names, weights=np.ones(3), rtol=1e-10)
    assert refined.harmonics == whole.harmonics
    scale = np.max(np.abs(whole.exponents))
    assert_allclose(refined.exponents, whole.exponents, rtol=0, atol=1e-12 * scale)
    assert_allclose(refined.change, whole.change, rtol=0, atol=1e-12)


def _transition_exponents(system: System) -> np.ndarray:
    """Floquet exponents from the monodromy matrix over 2 pi / Omega, Im in [0, Omega)."""

    def rhs(t: float, y: np.ndarray) -> np.ndarray:
        M, C, K = system(OMEGA * t)
        X = y.reshape(6, 6)
        A = np.block(
            [[np.zeros((3, 3)), np.eye(3)], [-np.linalg.solve(M, K), -np.linalg.solve(M, C)]]
        )
        return (A @ X).ravel()

    sol = scipy.integrate.solve_ivp(
        rhs, (0.0, 2 * np.pi / OMEGA), np.eye(6).ravel(), rtol=1e-12, atol=1e-13
    )
    s = np.log(np.linalg.eigvals(sol.y[:, -1].reshape(6, 6)).astype(complex)) * OMEGA / (2 * np.pi)
    return np.sort_complex(s.real + 1j * np.mod(s.imag, OMEGA))


def test_refined_hill_matches_the_transition_matrix() -> None:
    system = _system(0)
    result = floquet_hill(system, OMEGA, ["x", "y", "z"], weights=np.ones(3), rtol=1e-11)
    s = np.concatenate([result.exponents, result.exponents.conj()])
    # the integration's tolerance 1e-12 over a period of 2.1 s: exponents to 1e-8 1/s
    assert_allclose(
        np.sort_complex(s.real + 1j * np.mod(s.imag, OMEGA)),
        _transition_exponents(system),
        atol=1e-8,
    )


def test_degenerate_modes_fall_back_to_the_whole_eigen_solution() -> None:
    # two identical uncoupled oscillators: every exponent is double, the refined pairs
    # coincide and the whole eigenproblem decides the basis of each eigenspace
    def system(psi: float) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        k = 20.0 + 4.0 * np.cos(psi)
        return np.eye(2), 0.3 * np.eye(2), k * np.eye(2)

    samples = _samples(system)  # type: ignore[arg-type]
    w = np.ones(2)
    galerkin = hill._Galerkin(samples, 1)
    previous = hill._hill_representatives(hill._hill_pencil(galerkin, OMEGA, 1), OMEGA, 1, w)
    assert previous.s.size == 2
    pencil = hill._hill_pencil(galerkin, OMEGA, 3)
    assert hill._refined_representatives(pencil, OMEGA, 3, w, 1, previous) is None
