"""Integration grid of the flexbeam: its nodes and the stiffness table they interpolate.

``steps`` uniform steps along ``l`` with every table station added as a node, so that the
piecewise-linear stiffness is smooth inside each step and the order of the Runge-Kutta
scheme is kept (``docs/theory.md`` §4.3), and the scale ``cm = l / min(EA l^2, EI, GJ)``
of the nondimensional residuals. The shooting segments laid on the grid are
:func:`bearingless.flexbeam.shooting.segment_nodes`.
"""

from __future__ import annotations

import functools
from dataclasses import dataclass, field
from typing import Any

import numpy as np
from numpy.typing import NDArray

from .properties import FlexbeamProperties, stiffness_table

__all__ = ["Grid", "grid"]

Array = NDArray[np.float64]


@dataclass(frozen=True, slots=True)
class Grid:
    """Integration grid and interpolation table of one (properties, steps) pair."""

    nodes: Array
    seg: NDArray[np.int64]
    st: Array
    tab: Array
    C0: Array
    length: float
    cm: float  #: l / min(EA l^2, EI, GJ) [1/(N m)], turns moments into rotations
    ei_bending: float  #: min(EI_flap, EI_lag) along the span [N m^2]
    ea_nodes: Array  #: EA at the nodes [N], for the stretch check of every solution
    tip0: Array  #: undeformed tip l C0 e1 relative to the root [m]
    #: the compliances at the stage points of each Runge-Kutta tableau used on this
    #: grid, by the tableau's nodes ``c`` (:func:`bearingless.flexbeam.shooting.stage_compliances`)
    stages: dict[bytes, Any] = field(default_factory=dict, compare=False, repr=False)


@functools.lru_cache(maxsize=64)
def grid(props: FlexbeamProperties, steps: int) -> Grid:
    """Return the grid: ``steps`` uniform steps with every table station as a node."""
    if isinstance(steps, bool) or not isinstance(steps, int | np.integer) or steps < 1:
        raise ValueError(f"steps = {steps!r}: must be an integer >= 1")
    length = float(props.length)
    st_a, tab_a = stiffness_table(props)
    nodes = np.union1d(np.linspace(0.0, length, steps + 1), st_a)
    nodes = nodes[np.concatenate(([True], np.diff(nodes) > 1e-12 * length))]
    nodes[-1] = length
    mid = 0.5 * (nodes[1:] + nodes[:-1])
    seg = np.clip(np.searchsorted(st_a, mid) - 1, 0, len(st_a) - 2).astype(np.int64)
    stiff_min = min(float(tab_a[:, 1:].min()), float(tab_a[:, 0].min()) * length**2)
    ea_nodes = np.interp(nodes, st_a, tab_a[:, 0])
    C0 = props.C_hub_root
    tip0 = length * C0[:, 0]
    for a in (nodes, seg, st_a, tab_a, ea_nodes, C0, tip0):
        a.setflags(write=False)
    cm, ei_bending = length / stiff_min, float(tab_a[:, 2:].min())
    return Grid(nodes, seg, st_a, tab_a, C0, length, cm, ei_bending, ea_nodes, tip0)
