r"""Warm starts of a flexbeam pose solve: a neighbour's Newton step, a turned guess.

For :func:`bearingless.flexbeam.solve.solve_tip_pose`. A pose solve from a neighbouring
solution starts from the Newton step off it, taken with its exact stiffness, and
iterates with that Jacobian (chord steps), integrating the sensitivities only for the
converged state's tangent (:func:`from_neighbour`); a guess solved with other built-in
angles is first turned rigidly with its root, exact for the massless beam
(:func:`rotated`). ``docs/theory.md`` §4.2, "Newton, continuation, cold poses"; the
residuals are the six tip deflections of [H79] Eq. (3) in rotation-vector form.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import replace

import numpy as np
from numpy.typing import NDArray

from . import kernel, shooting
from .grid import Grid
from .shooting import Shooting, one_segment, segment_nodes, stage_compliances
from .solution import FlexbeamSolution

__all__ = ["PREDICTOR_ERROR", "compiled_from_neighbour", "from_neighbour", "rotated"]

Array = NDArray[np.float64]

#: Scaled residual of a start predicted from a neighbour, over the square of the scaled
#: pose change it was predicted across (measured 0.1 to 100 for the presets' flexbeams at
#: pose changes of 1e-9 to 5e-3), plus the neighbour's own residual: the start's expected
#: residual; where it meets the tolerance the first evaluation carries the sensitivities.
PREDICTOR_ERROR = 100.0


def rotated(solution: FlexbeamSolution, R: Array) -> FlexbeamSolution:
    r"""Return ``solution`` turned rigidly by the hub-frame rotation ``R``.

    A massless beam's equilibrium turned with its root is an equilibrium of the turned
    beam: every vector ``v -> R v``, every rotation ``C_hub_x -> R C_hub_x``, the
    elastic tip rotation ``C -> R C R^T`` and the tip stiffness ``K -> \mathrm{diag}(R,
    R)\, K\, \mathrm{diag}(R, R)^T``. The guess of a beam whose built-in angles
    (:math:`\beta_f, \zeta_f, \theta_f`) differ from this one's, turned by ``R =
    C_{hub,root} C_{hub,root,g}^T``, is then exact for this beam if nothing else differs:
    a sweep of a built-in angle warm-starts each pose solve as a sweep of the pitch does.
    """
    T = np.zeros((6, 6))
    T[0:3, 0:3] = T[3:6, 3:6] = R
    K = solution.stiffness
    return replace(
        solution,
        tip_force=R @ solution.tip_force,
        tip_moment=R @ solution.tip_moment,
        tip_displacement=R @ solution.tip_displacement,
        tip_rotation=R @ solution.tip_rotation @ R.T,
        root_force=R @ solution.root_force,
        root_moment=R @ solution.root_moment,
        positions=solution.positions @ R.T,
        rotations=R @ solution.rotations,
        internal_moments=solution.internal_moments @ R.T,
        stiffness=None if K is None else T @ K @ T.T,
    )


def from_neighbour(
    g: Grid,
    guess: FlexbeamSolution,
    u: Array,
    C: Array,
    r_t: Array,
    C_t: Array,
    tol: float,
    max_iter: int,
    converged: Callable[[Shooting, tuple[int, float, int, Array]], FlexbeamSolution | None],
) -> FlexbeamSolution | None:
    r"""Solve a pose from a neighbouring solution and its exact tip stiffness, or None.

    The start is the Newton step from the neighbour: its loads moved along its tangent,
    :math:`(F, M) = (F_g, M_g) + K_g\,(u - u_g,\ \log(C C_g^T))` (the pose change as
    displacement and hub-frame rotation vector, as ``K`` is defined), transferred to the
    target tip; then chord steps with the neighbour's Jacobian (:meth:`Shooting.chord`),
    or Newton if they stall, which must improve on the neighbour's residual at the new
    pose. Single shooting only: with interior shooting nodes (tension) the neighbour's
    shape there does not match the predicted loads (its moments are off by about ``(k
    l)^2`` times the pose change), a worse start than the neighbour itself, so None.
    ``converged`` turns a result into the solution (None unless converged).
    """
    assert guess.stiffness is not None
    loads, jac_inv = np.empty(6), np.empty((6, 6))
    delta, norm0 = kernel.neighbour_start(
        guess.stiffness, guess.tip_force, guess.tip_moment, guess.positions[-1],
        guess.tip_rotation, u - guess.tip_displacement, C, g.length, g.cm, loads, jac_inv,
    )  # fmt: skip
    if not (norm0 < np.inf and np.isfinite(loads).all()):
        return None
    F, M = loads[0:3], loads[3:6]
    sn = segment_nodes(g, float(np.sqrt(F @ F)))
    if sn.size > 2:
        return None
    sh = Shooting(g, sn)
    sh.start(F, M, guess, r_t)
    expected = PREDICTOR_ERROR * delta * delta + guess.residual
    sol = converged(sh, sh.chord(jac_inv, r_t, C_t, tol, max_iter, delta, norm0, expected))
    if sol is not None:
        return sol
    sh.start(F, M, guess, r_t)
    return converged(sh, sh.newton(kernel.POSE, M, r_t, C_t, tol, max_iter, norm0))


def compiled_from_neighbour(
    g: Grid,
    guess: FlexbeamSolution,
    u: Array,
    C: Array,
    tol: float,
    max_iter: int,
    steps: int,
) -> FlexbeamSolution | None:
    r"""Solve a pose as :func:`from_neighbour`, in one compiled call, or None.

    :func:`bearingless.flexbeam.kernel.warm_pose`: the start, the chord and Newton steps
    of :meth:`Shooting.chord`, the stiffness and the solution's fields of one shooting
    segment, for a guess that carries its stiffness. None where that path does not
    apply or does not converge (``u`` not finite, ``C`` not a rotation, the guess of
    other built-in angles, several shooting segments, a failed chord, a stretch ``1 +
    N/EA <= 0``): the caller then takes the general path, which raises the messages,
    turns the guess (:func:`rotated`) or runs Newton. ``u`` (3,) [m] and ``C`` (3, 3) [-]
    writable float64 arrays (the types the kernel is compiled for), ``steps`` recorded
    in the solution. The results equal :func:`from_neighbour`'s to round-off (its 6x6
    solves and products are loops instead of LAPACK and BLAS).
    """
    K = guess.stiffness
    assert K is not None
    A, b, c = shooting.TABLEAU
    ys = np.empty((g.nodes.size, kernel.N_STATE))
    out = np.empty(66)
    status, iters, res, stretch, _, _ = kernel.warm_pose(
        g.nodes, stage_compliances(g, c), A, b, g.C0, g.tip0, g.ea_nodes, one_segment(g),
        g.length, g.cm,
        g.ei_bending, shooting.KL_PER_SEGMENT, K, guess.tip_force, guess.tip_moment,
        guess.positions[-1], guess.tip_rotation, guess.tip_displacement, guess.rotations[0],
        guess.residual, u, C, tol, max_iter, PREDICTOR_ERROR, shooting.CHORD_CONTRACTION,
        ys, out,
    )  # fmt: skip
    if status != kernel.CONVERGED or not stretch > 0.0:
        return None
    ys.setflags(write=False)
    out.setflags(write=False)
    return FlexbeamSolution._frozen(
        tip_force=out[0:3],
        tip_moment=out[3:6],
        tip_displacement=out[6:9],
        tip_rotation=out[9:18].reshape(3, 3),
        root_force=out[18:21],
        root_moment=out[21:24],
        stations=g.nodes,
        positions=ys[:, 0:3],
        rotations=ys[:, 3:12].reshape(-1, 3, 3),
        internal_moments=ys[:, 12:15],
        iterations=iters,
        residual=res,
        steps=steps,
        stiffness=out[24:60].reshape(6, 6),
    )
