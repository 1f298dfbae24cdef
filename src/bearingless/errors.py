"""Exceptions raised by bearingless.

Every error a user can provoke derives from :class:`BearinglessError`, so a caller
(the CLI above all) can tell a bad input or a failed solve from a bug.
"""

from __future__ import annotations

__all__ = [
    "BearinglessError",
    "ConfigError",
    "ConvergenceError",
    "NotImplementedAnalysisError",
]


class BearinglessError(Exception):
    """Base class of the errors raised by bearingless."""


class ConfigError(BearinglessError, ValueError):
    """A configuration key has a bad name, type or value (CLI exit status 2)."""


class ConvergenceError(BearinglessError, RuntimeError):
    """A nonlinear solve did not converge (CLI exit status 1).

    The message names the solve, the operating point, the iteration count and the
    final residual.
    """


class NotImplementedAnalysisError(BearinglessError, NotImplementedError):
    """The requested analysis is not implemented yet (CLI exit status 1)."""
