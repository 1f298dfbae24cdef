"""Checks of the flexbeam solvers' arguments, and the vectors of their messages.

Each check returns the argument in the type the solvers compute with, or raises
``ValueError`` (``TypeError`` for a guess of the wrong type) naming the argument, its
value and what was expected.
"""

from __future__ import annotations

import numpy as np
from numpy.typing import ArrayLike, NDArray

from .kernel import ROTATION_TOL, ROTATION_TOL_DIAGONAL
from .solution import FlexbeamSolution

__all__ = ["check_guess", "fmt", "rotation_matrix", "vec3"]

Array = NDArray[np.float64]

#: Accepted departure from orthonormality of a rotation, |C^T C - I| (as np.allclose;
#: the compiled warm pose solve checks the same, kernel._warm_arguments_fit).
_EYE3 = np.eye(3)
_ORTHONORMAL = ROTATION_TOL + ROTATION_TOL_DIAGONAL * _EYE3


def vec3(name: str, value: ArrayLike, unit: str) -> Array:
    """Return ``value`` as a finite float (3,) array or raise ``ValueError`` naming it."""
    v = np.asarray(value, dtype=float)
    if v.shape != (3,) or not np.isfinite(v).all():
        raise ValueError(f"{name} = {value!r} {unit}: expected 3 finite hub components")
    return v


def rotation_matrix(name: str, value: ArrayLike) -> Array:
    """Return ``value`` as a float (3, 3) rotation matrix or raise ``ValueError`` naming it."""
    C = np.asarray(value, dtype=float)
    if C.shape != (3, 3) or not (np.abs(C.T @ C - _EYE3) <= _ORTHONORMAL).all():
        raise ValueError(f"{name} = {value!r}: expected a (3, 3) rotation matrix")
    return C


def check_guess(guess: FlexbeamSolution | None) -> None:
    """Raise ``TypeError`` unless ``guess`` is a flexbeam solution or None."""
    if guess is not None and not isinstance(guess, FlexbeamSolution):
        raise TypeError(f"guess = {guess!r}: expected a FlexbeamSolution or None")


def fmt(v: ArrayLike) -> str:
    """Return a vector as ``(x, y, z)`` with six significant digits, for messages."""
    return "(" + ", ".join(f"{x:.6g}" for x in np.asarray(v, dtype=float)) + ")"
