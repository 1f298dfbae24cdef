"""Top-level stability analysis: configuration in, :class:`StabilityResult` out.

The stage functions behind it (equilibrium, linearization, eigen-analysis) land with
the physics issues; until then :func:`analyze` raises
:class:`~bearingless.errors.NotImplementedAnalysisError`, never a fake result.
"""

from __future__ import annotations

from typing import Any

from .errors import NotImplementedAnalysisError

__all__ = ["analyze"]


def analyze(cfg: Any) -> Any:
    """Run the stability analysis selected by ``cfg.analysis.case``.

    Parameters
    ----------
    cfg
        A validated :class:`bearingless.config.Config`.

    Returns
    -------
    StabilityResult
        Equilibrium, eigenvalues and modes; ``.to_dict()`` gives the JSON of
        ``bearingless analyze --json`` and ``.format_table()`` the human table.

    Raises
    ------
    NotImplementedAnalysisError
        Always, until the blade model lands.
    """
    raise NotImplementedAnalysisError(
        f"analysis.case = {cfg.analysis.case!r}: the stability analysis is not implemented yet"
    )
