"""The compile policy of the package's numba kernels.

They are in ``flexbeam/kernel.py`` (the integrator, the shooting systems, the warm pose
solve), ``rotor/kernel.py`` (the blade loads), ``hub_fixed/kernel.py`` (the equilibrium's
Newton assembly and the linear matrices), ``rotor/blade.py`` (the motion energies) and
``linear/modes.py`` (the normalization and the motion shares of modes).

Every kernel is compiled ahead of its first call, cached on disk (so a second process
starts in a fraction of a second), without the GIL (so the threads of a sweep can run
it side by side) and with numpy's floating-point semantics (a division by zero gives
inf or nan, as in the numpy reference code, instead of raising).
"""

from __future__ import annotations

from collections.abc import Callable, Sequence
from pathlib import Path
from typing import Any, TypeVar, cast

from numba import njit

__all__ = ["cached", "jit"]

_Fn = TypeVar("_Fn", bound=Callable[..., Any])

#: Every kernel compiled through :func:`jit` so far (the modules imported).
_KERNELS: list[Any] = []


def jit(fn: _Fn) -> _Fn:
    """Compile ``fn`` with numba (cached on disk), keeping its signature for mypy.

    Parameters
    ----------
    fn
        A function of numpy arrays (float64, complex128, int64, bool) and scalars only
        (numba's nopython mode).

    Returns
    -------
    callable
        The compiled function, typed as ``fn``.
    """
    compiled = njit(cache=True, nogil=True, error_model="numpy")(fn)
    _KERNELS.append(compiled)
    return cast(_Fn, compiled)


def cached(kernels: Sequence[Any] | None = None) -> bool:
    """Return whether every kernel imported so far has its compiled code on disk.

    False on a first run (or after an upgrade): the next calls compile, for tens of
    seconds, which the command line says beforehand. Reads numba's cache index paths
    (an internal of numba: if they cannot be read, the answer is True, and no note).

    Parameters
    ----------
    kernels
        The compiled functions to look at (default: every one made by :func:`jit`).

    Returns
    -------
    bool
        Whether none of them needs compiling.
    """
    try:
        return all(
            Path(k._cache._cache_file._index_path).exists()
            for k in (_KERNELS if kernels is None else kernels)
        )
    except AttributeError:  # another numba: no note rather than a wrong one
        return True
