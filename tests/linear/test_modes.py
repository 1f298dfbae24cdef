"""Tests of bearingless.linear.eigen: eigenvalues, sorting, participation and labels."""

from __future__ import annotations

import json
import subprocess
import sys

import numpy as np
import pytest
from numpy.testing import assert_allclose

from bearingless.errors import BearinglessError
from bearingless.linear import (
    assign_motions,
    first_order_form,
    first_order_modes,
    modes_from_eigenvectors,
    motion_shares,
    number_duplicates,
    second_order_modes,
    state_matrix,
)


def _random_system(rng: np.random.Generator, n: int) -> tuple[np.ndarray, ...]:
    """SPD mass, general damping (with a gyroscopic part), SPD stiffness."""
    a = rng.normal(size=(n, n))
    M = a @ a.T + n * np.eye(n)
    b = rng.normal(size=(n, n))
    K = b @ b.T + np.eye(n)
    g = rng.normal(size=(n, n))
    C = 0.1 * np.eye(n) + 0.5 * (g - g.T) + 0.05 * rng.normal(size=(n, n))
    return M, C, K


@pytest.mark.parametrize(
    ("m", "c", "k"),
    [(1.0, 0.0, 4.0), (2.0, 0.3, 50.0), (1084.7, 4067.5, 2.5e5)],
    ids=["undamped", "light", "hammond-like"],
)
def test_single_dof_closed_form(m: float, c: float, k: float) -> None:
    # s = -c/(2m) +- i sqrt(k/m - (c/2m)^2): the underdamped oscillator
    modes = second_order_modes([[m]], [[c]], [[k]], ["x"], rotor_speed=10.0)
    assert len(modes) == 1
    mode = modes[0]
    omega_n = np.sqrt(k / m)
    zeta = c / (2.0 * np.sqrt(k * m))
    # 2x2 pencil solved by QZ: relative error a few eps of |s|
    assert_allclose(mode.sigma, zeta * omega_n, rtol=1e-12, atol=1e-14 * omega_n)
    assert_allclose(mode.omega, omega_n * np.sqrt(1.0 - zeta**2), rtol=1e-12)
    assert_allclose(mode.damping_ratio, zeta, rtol=1e-12, atol=1e-15)
    assert_allclose(mode.frequency_per_rev, mode.omega / 10.0, rtol=1e-15)
    assert mode.participation == {"x": 1.0}
    assert mode.label == "x"


def test_gyroscopic_conservative_quartic() -> None:
    # M q'' + G q' + K q = 0 with G skew: det = m1 m2 s^4 + (m1 k2 + m2 k1 + g^2) s^2 + k1 k2,
    # so s = i omega with omega^2 = (B -+ sqrt(B^2 - 4 m1 m2 k1 k2)) / (2 m1 m2).
    m1, m2, k1, k2, g = 2.0, 3.0, 5.0, 40.0, 7.0
    M = np.diag([m1, m2])
    G = np.array([[0.0, g], [-g, 0.0]])
    K = np.diag([k1, k2])
    modes = second_order_modes(M, G, K, ["a", "b"])
    B = m1 * k2 + m2 * k1 + g**2
    disc = np.sqrt(B**2 - 4.0 * m1 * m2 * k1 * k2)
    omega = np.sqrt([(B - disc) / (2 * m1 * m2), (B + disc) / (2 * m1 * m2)])
    assert_allclose(modes.omega, omega, rtol=1e-12)
    # conservative: sigma = 0 up to round-off, a few eps times the largest |s| (~5 rad/s)
    assert_allclose(modes.sigma, 0.0, atol=1e-13 * omega.max())
    for j in range(2):
        s = modes.eigenvalues[j]
        residual = (M * s**2 + G * s + K) @ modes.vectors[:, j]
        assert_allclose(residual, 0.0, atol=1e-12 * np.abs(K).max())


def test_overdamped_real_roots_sorted_by_sigma() -> None:
    # s = (-c +- sqrt(c^2 - 4 m k)) / (2 m): two real roots, omega = 0, sorted by sigma
    m, c, k = 1.0, 5.0, 4.0
    modes = second_order_modes([[m]], [[c]], [[k]], ["x"], labels={"x": "lag"})
    assert len(modes) == 2
    assert_allclose(modes.omega, 0.0, atol=0.0)
    assert_allclose(modes.sigma, [1.0, 4.0], rtol=1e-13)
    assert_allclose(modes.damping_ratio, [1.0, 1.0], rtol=1e-15)
    assert modes.labels == ("lag", "lag 2")


def test_rigid_body_root_has_zero_damping_ratio() -> None:
    # a free mass: s = 0 (twice) and a spring-mass pair
    M = np.diag([1.0, 1.0])
    K = np.array([[0.0, 0.0], [0.0, 9.0]])
    modes = second_order_modes(M, np.zeros((2, 2)), K, ["X", "x"])
    assert np.all(np.isfinite(modes.damping_ratio))
    zero = np.abs(modes.eigenvalues) < 1e-12
    assert zero.sum() == 2
    assert_allclose(modes.damping_ratio[zero], 0.0, atol=0.0)


@pytest.mark.parametrize("seed", [0, 1, 2, 3])
def test_sorting_count_and_participation(seed: int) -> None:
    rng = np.random.default_rng(seed)
    n = 6
    M, C, K = _random_system(rng, n)
    names = [f"q{i}" for i in range(n)]
    modes = second_order_modes(M, C, K, names)
    n_real = int(np.sum(modes.omega == 0.0))
    assert 2 * (len(modes) - n_real) + n_real == 2 * n
    om, sg = modes.omega, modes.sigma
    assert np.all(np.diff(om) >= 0.0)
    ties = np.diff(om) == 0.0
    assert np.all(np.diff(sg)[ties] >= 0.0)
    # rows sum to 1 (normalization: round-off only)
    assert_allclose(modes.participation.sum(axis=1), 1.0, rtol=1e-14)
    assert np.all(modes.participation >= 0.0)
    for j in range(len(modes)):
        s = modes.eigenvalues[j]
        v = modes.vectors[:, j]
        assert_allclose((M * s**2 + C * s + K) @ v, 0.0, atol=1e-10 * np.abs(K).max())
        assert_allclose(np.sum(np.diag(M) * np.abs(v) ** 2), 1.0, rtol=1e-13)


@pytest.mark.parametrize("seed", [10, 11, 12])
def test_participation_invariant_to_coordinate_scaling(seed: int) -> None:
    # q = D q': Lagrange's equations transform by congruence, M' = D M D (also C, K)
    rng = np.random.default_rng(seed)
    n = 5
    M, C, K = _random_system(rng, n)
    D = np.diag(10.0 ** rng.uniform(-1.5, 1.5, size=n))
    names = [f"q{i}" for i in range(n)]
    a = second_order_modes(M, C, K, names)
    b = second_order_modes(D @ M @ D, D @ C @ D, D @ K @ D, names)
    # the same eigenvalues; D spans 3 decades, so D M D is conditioned up to 1e6 worse
    # than M and the 1e-15 round-off of QZ grows to ~1e-10
    assert_allclose(b.eigenvalues, a.eigenvalues, rtol=1e-9)
    assert_allclose(b.participation, a.participation, atol=1e-9)
    assert a.labels == b.labels


@pytest.mark.parametrize("seed", [20, 21, 22])
def test_permutation_of_dofs_changes_nothing(seed: int) -> None:
    rng = np.random.default_rng(seed)
    n = 6
    M, C, K = _random_system(rng, n)
    names = [f"q{i}" for i in range(n)]
    perm = rng.permutation(n)
    P = np.eye(n)[:, perm]
    a = second_order_modes(M, C, K, names)
    b = second_order_modes(P.T @ M @ P, P.T @ C @ P, P.T @ K @ P, [names[i] for i in perm])
    assert_allclose(b.eigenvalues, a.eigenvalues, rtol=1e-11)
    for j in range(len(a)):
        pa, pb = a[j].participation, b[j].participation
        assert_allclose([pb[k] for k in names], [pa[k] for k in names], atol=1e-11)
    assert a.labels == b.labels


def test_labels_from_mapping_with_suffixes_only_when_needed() -> None:
    # three uncoupled oscillators: lag at 1 and 3 rad/s, flap at 2 rad/s
    M = np.eye(3)
    K = np.diag([1.0, 4.0, 9.0])
    modes = second_order_modes(
        M, 0.01 * np.eye(3), K, ["zeta", "beta", "zeta2"],
        labels={"zeta": "lag", "zeta2": "lag", "beta": "flap"},
    )  # fmt: skip
    assert modes.labels == ("lag", "flap", "lag 2")


def test_to_dict_is_json_with_the_documented_keys() -> None:
    modes = second_order_modes(np.eye(2), 0.1 * np.eye(2), np.diag([1.0, 2.0]), ["u", "w"])
    d = json.loads(json.dumps(modes.to_dict()))
    assert d["dof_names"] == ["u", "w"]
    assert d["rotor_speed"] is None
    assert set(d["modes"][0]) == {
        "label", "sigma", "omega", "damping_ratio", "frequency_per_rev", "participation",
    }  # fmt: skip
    assert d["modes"][0]["frequency_per_rev"] is None


def test_modes_are_immutable() -> None:
    modes = second_order_modes([[1.0]], [[0.1]], [[1.0]], ["x"])
    with pytest.raises(ValueError, match="read-only"):
        modes.eigenvalues[0] = 0.0
    with pytest.raises(AttributeError):
        modes.labels = ("y",)  # type: ignore[misc]


def test_index_out_of_range() -> None:
    modes = second_order_modes([[1.0]], [[0.1]], [[1.0]], ["x"])
    assert modes[-1].label == "x"
    with pytest.raises(IndexError, match="out of range"):
        modes[1]


def test_singular_mass_is_rejected_by_name() -> None:
    M = np.diag([1.0, 0.0])
    with pytest.raises(BearinglessError, match=r"M is singular: reciprocal condition number"):
        second_order_modes(M, np.zeros((2, 2)), np.eye(2), ["a", "b"])
    with pytest.raises(BearinglessError, match=r"M is singular"):
        state_matrix(M, np.zeros((2, 2)), np.eye(2))


@pytest.mark.parametrize(
    ("kwargs", "match"),
    [
        ({"dof_names": ["a", "a"]}, r"dof_names: duplicate"),
        ({"weights": [1.0, -1.0]}, r"weights: must be > 0"),
        ({"rotor_speed": 0.0}, r"rotor_speed = 0.0 rad/s"),
    ],
    ids=["duplicate-names", "negative-weight", "zero-rotor-speed"],
)
def test_bad_arguments_are_named(kwargs: dict[str, object], match: str) -> None:
    args: dict[str, object] = {"dof_names": ["a", "b"]}
    args.update(kwargs)
    with pytest.raises(BearinglessError, match=match):
        second_order_modes(np.eye(2), np.zeros((2, 2)), np.eye(2), **args)  # type: ignore[arg-type]


def test_complex_matrix_is_rejected() -> None:
    with pytest.raises(BearinglessError, match=r"K: must be real"):
        second_order_modes([[1.0]], [[0.0]], [[1.0 + 1j]], ["x"])


def test_first_order_form_and_state_matrix_agree() -> None:
    rng = np.random.default_rng(5)
    M, C, K = _random_system(rng, 4)
    A, E = first_order_form(M, C, K)
    assert_allclose(np.linalg.solve(E, A), state_matrix(M, C, K), atol=1e-13)
    names = list("abcd")
    a = second_order_modes(M, C, K, names)
    b = first_order_modes(
        state_matrix(M, C, K), displacement=range(4), dof_names=names, weights=np.diag(M)
    )
    assert_allclose(b.eigenvalues, a.eigenvalues, rtol=1e-11)
    assert_allclose(b.participation, a.participation, atol=1e-11)


def test_extra_first_order_state_without_displacement() -> None:
    # oscillator (omega = 2 rad/s) plus a decoupled first-order state x3' = -0.5 x3
    A, E = first_order_form([[1.0]], [[0.0]], [[4.0]])
    A = np.block([[A, np.zeros((2, 1))], [np.zeros((1, 2)), -0.5 * np.ones((1, 1))]])
    E = np.block([[E, np.zeros((2, 1))], [np.zeros((1, 2)), np.ones((1, 1))]])
    modes = first_order_modes(A, E=E, displacement=[0], dof_names=["x"], weights=[1.0])
    assert len(modes) == 2
    assert modes.labels == ("state", "x")
    assert_allclose(modes.sigma[0], 0.5, rtol=1e-14)
    assert_allclose(modes.participation[0], 0.0, atol=0.0)


def test_take_reorders_without_renaming() -> None:
    modes = second_order_modes(np.eye(2), np.zeros((2, 2)), np.diag([1.0, 4.0]), ["a", "b"])
    swapped = modes.take([1, 0])
    assert swapped.labels == ("b", "a")
    assert_allclose(swapped.omega, [2.0, 1.0], rtol=1e-14)


@pytest.mark.parametrize(
    "module",
    [
        "bearingless.linear.eigen",
        "bearingless.coupled.multiblade",
        "bearingless.linear.floquet",
        "bearingless.sweep.tracking",
    ],
)
def test_linear_system_modules_do_not_import_matplotlib(module: str) -> None:
    code = f"import sys, {module}; assert 'matplotlib' not in sys.modules"
    subprocess.run([sys.executable, "-c", code], check=True)


# --------------------------------------------------------------------------- motion names


def _best_by_enumeration(shares: np.ndarray, capacity: list[int]) -> float:
    """Return the largest log product of shares over the assignments within capacity."""
    import itertools

    n, k = shares.shape
    best = -np.inf
    for choice in itertools.product(range(k), repeat=n):
        if all(choice.count(f) <= capacity[f] for f in range(k)):
            best = max(best, float(np.sum(np.log(shares[np.arange(n), choice]))))
    return best


@pytest.mark.parametrize("seed", range(6))
def test_assign_motions_is_the_likeliest_assignment(seed: int) -> None:
    """The assignment is the likeliest one, by enumeration.

    Oracle: exhaustive enumeration of the assignments of 5 modes to 3 motions with
    capacities 2, 2, 1 (all slots filled); the product of the chosen shares equals the
    enumerated best to round-off.
    """
    rng = np.random.default_rng(seed)
    shares = rng.dirichlet(np.ones(3), size=5)
    which = assign_motions(shares, [2, 2, 1])
    assert [int(np.sum(which == f)) for f in range(3)] == [2, 2, 1]
    got = float(np.sum(np.log(shares[np.arange(5), which])))
    assert got == pytest.approx(_best_by_enumeration(shares, [2, 2, 1]), abs=1e-12)


@pytest.mark.parametrize("seed", range(4))
def test_assign_motions_does_not_depend_on_the_scale_of_a_motion(seed: int) -> None:
    """The assignment does not depend on one motion's scale.

    Scaling one motion's energies (say the body's against the blades') and
    renormalizing the shares leaves the assignment unchanged when every slot is filled:
    each mode's log share moves by a constant of its own, each motion's by one of its.
    """
    rng = np.random.default_rng(seed)
    energy = rng.uniform(0.01, 1.0, size=(6, 3))
    capacity = [3, 2, 1]
    before = assign_motions(energy / energy.sum(1, keepdims=True), capacity)
    energy[:, 1] *= 1e3
    after = assign_motions(energy / energy.sum(1, keepdims=True), capacity)
    assert before.tolist() == after.tolist()


def test_the_one_torsion_mode_keeps_its_name() -> None:
    """The torsion mode is named torsion though it mostly flaps.

    The hub-fixed blade of the nominal preset (shares rounded from its analysis): the
    torsion mode's energy is 0.93 flap, but the flap modes are purer and nobody else has
    torsion; a lag mode that flaps more than it lags stays lag. A sum of shares would
    give the same answer here, the product is what decides the coupled cases.
    """
    # motions lag, flap, torsion, axial; modes lag, flap, torsion, flexbeam x 3
    shares = np.array(
        [
            [0.20, 0.80, 0.00, 0.00],
            [0.00, 1.00, 0.00, 0.00],
            [0.00, 0.93, 0.07, 0.00],
            [0.00, 1.00, 0.00, 0.00],
            [1.00, 0.00, 0.00, 0.00],
            [0.00, 0.00, 0.00, 1.00],
        ]
    )
    assert assign_motions(shares, [2, 2, 1, 1]).tolist() == [0, 1, 2, 1, 0, 3]


def test_modes_beyond_the_slots_go_to_the_states_or_their_largest_share() -> None:
    """Modes beyond the slots are the states', else their largest share's.

    With a state motion (capacity None) a mode left over is its when the states hold
    more of its energy than any other motion; otherwise, and without states, a second
    root of an overdamped pair takes its largest share.
    """
    shares = np.array([[0.9, 0.1], [0.3, 0.7], [0.6, 0.4]])
    # the second mode is the state's (0.7 of it); the third, mostly motion 0, is the
    # second root of an overdamped pair of it (massless states have no modes)
    assert assign_motions(shares, [1, None]).tolist() == [0, 1, 0]
    assert assign_motions(shares[:, :1] * 0 + 1.0, [1]).tolist() == [0, 0, 0]
    with pytest.raises(BearinglessError, match="capacities"):
        assign_motions(shares, [1])


def test_motion_shares_weigh_rates_by_the_eigenvalue_and_states_by_themselves() -> None:
    """Rates weigh by |s|^2, states by themselves.

    Two coordinates, one a displacement (energy of its rate) and one a state (energy
    of its value): at |s| = 2 the displacement's energy is 4 times its form.
    """
    E = np.array([np.diag([1.0, 0.0]), np.diag([0.0, 1.0])])
    v = np.array([[1.0], [1.0]])
    plain = motion_shares(v, E)
    assert_allclose(plain, [[0.5, 0.5]], rtol=1e-15)
    scaled = motion_shares(v, E, [2.0j], [False, True])
    assert_allclose(scaled, [[0.8, 0.2]], rtol=1e-15)
    with pytest.raises(BearinglessError, match="eigenvalues"):
        motion_shares(v, E, None, [False, True])


@pytest.mark.parametrize("seed", [0, 1, 2])
def test_normalization_is_the_numpy_formulas(seed: int) -> None:
    """The compiled normalization equals the numpy formulas of Modes' Notes.

    Oracle: ``p_ij = w_i |v_ij|^2 / sum_k w_k |v_kj|^2`` and ``v_j / (phase sqrt(sum))``
    written with numpy, on random complex vectors with one mode without displacements.
    The same operations in another order: a few roundings, bounded by 1e-14 (measured
    a few 1e-16); the labels (the dominant coordinate) identical.
    """
    rng = np.random.default_rng(seed)
    n_dof, n_modes = 5, 7
    s = rng.normal(size=n_modes) + 1j * rng.uniform(0.1, 5.0, size=n_modes)
    V = rng.normal(size=(n_dof, n_modes)) + 1j * rng.normal(size=(n_dof, n_modes))
    V[:, 3] = 0.0
    w = rng.uniform(0.5, 2.0, size=n_dof)
    names = [f"q{i}" for i in range(n_dof)]
    modes = modes_from_eigenvectors(s, V, dof_names=names, weights=w)
    order = np.lexsort((-s.real, s.imag))
    Vs = V[:, order]
    energy = w[:, None] * np.abs(Vs) ** 2
    total = energy.sum(axis=0)
    assert_allclose(modes.eigenvalues, s[order], rtol=0, atol=0)
    dominant = energy.argmax(axis=0).tolist()
    raw = [names[i] if t > 0.0 else "state" for i, t in zip(dominant, total, strict=True)]
    assert modes.labels == number_duplicates(raw)
    for j in range(n_modes):
        if total[j] == 0.0:
            assert_allclose(modes.participation[j], 0.0, atol=0)
            assert_allclose(modes.vectors[:, j], 0.0, atol=0)
            continue
        peak = Vs[np.argmax(energy[:, j]), j]
        ref = Vs[:, j] / (peak / abs(peak) * np.sqrt(total[j]))
        assert_allclose(modes.vectors[:, j], ref, rtol=0, atol=1e-14 * np.abs(ref).max())
        assert_allclose(modes.participation[j], energy[:, j] / total[j], rtol=0, atol=1e-14)


@pytest.mark.parametrize("seed", [0, 1])
def test_motion_shares_are_the_numpy_quadratic_forms(seed: int) -> None:
    """The compiled quadratic forms equal numpy's ``Re(conj(v) . E_f v)``.

    Oracle: the einsum of the batched products; random symmetric E_f and complex v;
    sums of 36 products in another order, bounded by 1e-14 of the largest share.
    """
    rng = np.random.default_rng(seed)
    V = rng.normal(size=(6, 6)) + 1j * rng.normal(size=(6, 6))
    a = rng.normal(size=(4, 6, 6))
    E = a @ np.swapaxes(a, 1, 2)
    e = np.einsum("dj,fdj->jf", V.conj(), E @ V).real
    ref = np.maximum(e, 0.0) / np.maximum(e, 0.0).sum(axis=1, keepdims=True)
    assert_allclose(motion_shares(V, E), ref, rtol=0, atol=1e-14)


def test_the_order_is_numpys_lexsort_with_ties_and_nan() -> None:
    """Modes come in the order of ``numpy.lexsort((-s.real, s.imag))`` (stable).

    Oracle: numpy's sort, on eigenvalues drawn from a few values (ties in omega and
    sigma, signed zeros, NaN, negative Im(s) folded onto the conjugate): identical order.
    """
    rng = np.random.default_rng(5)
    for trial in range(300):
        n = int(rng.integers(1, 9))
        re = rng.choice([-1.0, 0.0, -0.0, 1.0, 2.0, np.nan], size=n)
        im = rng.choice([0.0, 1.0, -1.0, 3.0, np.nan], size=n) if trial % 2 else rng.normal(size=n)
        s = re + 1j * im
        V = rng.normal(size=(3, n)) + 1j * rng.normal(size=(3, n))
        modes = modes_from_eigenvectors(s, V, dof_names=["a", "b", "c"], weights=[1.0, 2.0, 3.0])
        folded = np.where(s.imag < 0.0, s.conj(), s)
        order = np.lexsort((-folded.real, folded.imag))
        assert np.array_equal(modes.eigenvalues, folded[order], equal_nan=True), s
        flip = (s.imag < 0.0)[order]
        raw = np.where(flip[None, :], V[:, order].conj(), V[:, order])
        # the vectors are those columns, rescaled by a complex number each
        ratio = modes.vectors / raw
        assert_allclose(ratio, np.broadcast_to(ratio[:1], ratio.shape), rtol=1e-13)
