r"""Our analogs of the figures of [H79], Figs. 5-17: what each sweeps, and what it shows.

Each :class:`PaperFigure` names the paper's caption, one line on what the paper found,
the swept key and range, and its curves: a built-in preset, the keys that depart from
it (the caption's "parameters that depart from the nominal values") and the mode shown.
Figs. 5-12 are hub-fixed sweeps of the blade pitch :math:`\theta_{0.75}` = 0..0.3 rad,
the paper's range; Figs. 13-17 sweep the rotor speed :math:`\bar\Omega` with the body
free (subcases A, air resonance, and B, ground resonance).

Every curve is one tracked mode (:class:`bearingless.sweep.Track`), never a pointwise
pick: the mode is chosen at one end of the sweep and followed from there
(:func:`select_mode`); on a coupled sweep the lag modes are the regressing
(:math:`\Omega - \omega_\zeta`) and progressing (:math:`\Omega + \omega_\zeta`) ones.

What "ours shows" is generated from the numbers (:meth:`FigureData.ours`), never
written by hand. The figures are written by :func:`write_figures` (``bearingless
figures``): a PNG, the CSV behind it and an ``index.md`` that places them in order.
Nothing here imports matplotlib until a figure is drawn.

Examples
--------
>>> FIGURES[8].curves[1].name
'K̄_θ = 0.099'
>>> FIGURES[17].key
'rotor.speed_ratio'
"""

from __future__ import annotations

import io
import math
import os
import textwrap
import time
from collections.abc import Callable, Iterable, Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np
from numpy.typing import NDArray

from .config import Config, dumps_toml, load_config, replace_key
from .errors import BearinglessError, NotImplementedAnalysisError
from .io import write_text
from .sweep import SweepResult, Track, _caller_runs, describe_key, sweep

__all__ = [
    "FIGURES",
    "Curve",
    "CurveData",
    "FigureData",
    "PaperFigure",
    "TorqueTube",
    "compute_figures",
    "index_markdown",
    "render_figure",
    "select_mode",
    "write_figures",
]


@dataclass(frozen=True, slots=True)
class TorqueTube:
    r"""``control.torque_tube_stiffness`` given by its nondimensional value.

    Attributes
    ----------
    nondimensional
        :math:`\bar K_\theta` [-]; :math:`K_\theta = \bar K_\theta I_\beta \Omega_0^2`
        [N m/rad] with the preset's ``blade.flap_inertia`` and ``rotor.nominal_speed``
        (``docs/presets.md``, case II).
    """

    nondimensional: float

    def resolve(self, cfg: Config) -> float:
        r"""Return :math:`K_\theta` [N m/rad] for a configuration.

        Parameters
        ----------
        cfg
            The configuration supplying ``I_beta`` and ``Omega_0``.

        Returns
        -------
        float
            The dimensional torque-tube stiffness.
        """
        return self.nondimensional * cfg.blade.flap_inertia * cfg.rotor.nominal_speed**2

    def __str__(self) -> str:
        return f"{self.nondimensional:g} I_beta Omega_0^2 (K-theta-bar = {self.nondimensional:g})"


@dataclass(frozen=True, slots=True)
class Curve:
    """One curve of a figure: a preset, the keys that depart from it, and a mode.

    Attributes
    ----------
    name
        Legend entry, in the paper's notation.
    preset
        Built-in preset the curve starts from.
    settings
        ``(key, value)`` pairs applied to the preset; a value may be a
        :class:`TorqueTube`.
    link
        ``(key, varied key)`` pairs: keys that follow the swept key.
    mode
        ``"lag"``, ``"torsion"`` or ``"flap"`` (by content, hub fixed) or a mode label
        (``"regressing lag"``).
    """

    name: str
    preset: str
    settings: tuple[tuple[str, Any], ...] = ()
    link: tuple[tuple[str, str], ...] = ()
    mode: str = "lag"

    def config(self) -> Config:
        """Return the curve's base configuration: the preset with its settings.

        Returns
        -------
        Config
            Validated.
        """
        cfg = load_config(self.preset)
        for key, value in self.settings:
            resolved = value.resolve(cfg) if isinstance(value, TorqueTube) else value
            cfg = replace_key(cfg, key, resolved)
        return cfg

    def describe(self) -> str:
        """Return the curve's definition in words, for the index.

        Returns
        -------
        str
            E.g. ``"preset case-I, flexbeam.pitch follows analysis.pitch"``.
        """
        parts = [f"preset `{self.preset}`"]
        parts += [f"`{k} = {_value_text(v)}`" for k, v in self.settings]
        parts += [f"`{k}` follows `{v}`" for k, v in self.link]
        return ", ".join(parts) + f"; mode: {self.mode}"


def _value_text(value: Any) -> str:
    if isinstance(value, TorqueTube):
        return str(value)
    if isinstance(value, list | tuple):
        return "[" + ", ".join(str(v) for v in value) + "]"
    return str(value)


@dataclass(frozen=True, slots=True)
class PaperFigure:
    """One figure of [H79] and our analog of it.

    Attributes
    ----------
    number
        The paper's figure number (5-17).
    caption
        The paper's caption, verbatim.
    found
        One line on what the paper found (from its text).
    key
        The swept key.
    start, stop, count
        The swept range [the key's unit] and the number of points.
    curves
        The curves drawn.
    """

    number: int
    caption: str
    found: str
    key: str
    start: float
    stop: float
    count: int
    curves: tuple[Curve, ...]

    def values(self, count: int | None = None) -> NDArray[np.float64]:
        """Return the swept values.

        Parameters
        ----------
        count
            Number of points (default: the figure's).

        Returns
        -------
        numpy.ndarray
            Equally spaced from ``start`` to ``stop``.
        """
        return np.linspace(self.start, self.stop, count or self.count)


# --------------------------------------------------------------------------- the figures

_PITCH = "analysis.pitch"
_SPEED = "rotor.speed_ratio"
_PRECONE = 0.025  # [rad], the paper's value of beta_f and beta_b (Figs. 7, 10, 14, 17)
# subcase A ([H79] "Configuration Properties"): hover, thrust = weight, gimballed stand
# with X and Y suppressed; subcase B: on the landing gear at zero thrust, X, Y, roll,
# pitch free; as the presets air-resonance-IIA and ground-resonance-IIB do for case II
_AIR = (("analysis.case", "air_resonance"), ("fuselage.degrees_of_freedom", ["roll", "pitch"]))
_GROUND = (
    ("analysis.case", "ground_resonance"),
    ("analysis.thrust", 0.0),
    ("fuselage.degrees_of_freedom", ["X", "Y", "roll", "pitch"]),
)
_REGRESSING = "Ω − ω_ζ (regressing lag)"
_PROGRESSING = "Ω + ω_ζ (progressing lag)"


def _pitch_figure(number: int, caption: str, found: str, *curves: Curve) -> PaperFigure:
    return PaperFigure(number, caption, found, _PITCH, 0.0, 0.3, 31, curves)


def _speed_figure(number: int, caption: str, found: str, *curves: Curve) -> PaperFigure:
    return PaperFigure(number, caption, found, _SPEED, 0.5, 1.2, 36, curves)


def _lag_pair(preset: str, settings: tuple[tuple[str, Any], ...] = ()) -> tuple[Curve, Curve]:
    return (
        Curve(_REGRESSING, preset, settings, mode="regressing lag"),
        Curve(_PROGRESSING, preset, settings, mode="progressing lag"),
    )


#: Our analog of each figure of [H79], by number.
FIGURES: dict[int, PaperFigure] = {
    f.number: f
    for f in (
        _pitch_figure(
            5,
            "Effect of flexbeam pitch angle on the lead-lag damping vs blade pitch angle, "
            "case I, hub-fixed.",
            "Lag damping increases with pitch; θ_f = θ_0.75 is slightly more stable than "
            "θ_f = 0 at low to moderate θ_0.75 (more flap-lag coupling from pitched-up "
            "flexbeam principal axes).",
            Curve("θ_f = 0", "case-I"),
            Curve("θ_f = θ_0.75", "case-I", link=(("flexbeam.pitch", _PITCH),)),
        ),
        _pitch_figure(
            6,
            "Effect of blade and flexbeam precone on the lead-lag damping vs blade pitch "
            "angle, case I, hub-fixed.",
            "β_f is destabilizing and β_b is stabilizing for this configuration "
            "(comparing Figs. 5 and 6).",
            Curve("β_f = β_b = 0", "case-I"),
            Curve("β_f = 0.025", "case-I", (("flexbeam.precone", _PRECONE),)),
            Curve("β_b = 0.025", "case-I", (("blade.precone", _PRECONE),)),
        ),
        _pitch_figure(
            7,
            "Effects of blade precone on the lead-lag damping vs pitch angle, case II, hub-fixed.",
            "Positive blade precone β_b stabilizes case II, consistent with hingeless-rotor "
            "analyses.",
            Curve("β_b = 0", "case-II"),
            Curve("β_b = 0.025", "case-II", (("blade.precone", _PRECONE),)),
        ),
        _pitch_figure(
            8,
            "Effect of torque tube stiffness on the lead-lag damping vs blade pitch angle, "
            "case II, hub-fixed.",
            "Raising the torque-tube stiffness K̄_θ from the nominal 0.009 to 0.099 is "
            "strongly destabilizing (less pitch-lag coupling).",
            Curve("K̄_θ = 0.009", "case-II"),
            Curve(
                "K̄_θ = 0.099",
                "case-II",
                (("control.torque_tube_stiffness", TorqueTube(0.099)),),
            ),
        ),
        _pitch_figure(
            9,
            "Effect of pitch arm location on the lead-lag damping vs pitch angle, case III, "
            "hub-fixed, leading edge (L) and trailing edge (T) pitch arms.",
            "The trailing-edge pitch arm (T) is much more stable than the leading-edge one "
            "(L): the pitch-lag and pitch-flap couplings change sign.",
            Curve("L", "case-III-L"),
            Curve("T", "case-III-T"),
        ),
        _pitch_figure(
            10,
            "Effect of blade and flexbeam precone on the lead-lag damping vs pitch angle, "
            "case III, hub-fixed, leading edge (L) and trailing edge (T) pitch arms.",
            "Case III is strongly sensitive to β_b; with β_b = 0.025 the T arm has somewhat "
            "more damping than the other cases at zero thrust.",
            Curve("L, β_b = 0.025", "case-III-L", (("blade.precone", _PRECONE),)),
            Curve("T, β_b = 0.025", "case-III-T", (("blade.precone", _PRECONE),)),
            Curve("L, β_f = 0.025", "case-III-L", (("flexbeam.precone", _PRECONE),)),
            Curve("T, β_f = 0.025", "case-III-T", (("flexbeam.precone", _PRECONE),)),
        ),
        _pitch_figure(
            11,
            "Effect of inboard pitch arm location on the lead-lag damping vs pitch angle, "
            "case III, hub-fixed, leading edge (L) and trailing edge (T) pitch arms, "
            "ũ_1 = 0, x̃_1 = −1.",
            "Moving the pitch link inboard reverses the stability trends of L and T (the "
            "equivalent pitch couplings change sign).",
            Curve("L, inboard", "case-III-L-inboard"),
            Curve("T, inboard", "case-III-T-inboard"),
        ),
        _pitch_figure(
            12,
            "Effect of snubber on the lead-lag damping vs pitch angle, case IV, hub-fixed, "
            "leading edge (L) and trailing edge (T) pitch arms (torsion mode damping also "
            "shown for L).",
            "With the snubber the T arm is less stable than in case III; the torsion mode "
            "of L is lightly damped enough to be shown.",
            Curve("L, lag", "case-IV-L"),
            Curve("T, lag", "case-IV-T"),
            Curve("L, torsion", "case-IV-L", mode="torsion"),
        ),
        _speed_figure(
            13,
            "Coupled rotor-body in hover lead-lag damping vs dimensionless rotor angular "
            "velocity, case IIA.",
            "Body coupling makes the Ω ± ω_ζ dampings differ; unstable below Ω̄ = 0.632, "
            "and the damping deteriorates beyond Ω̄ = 1.",
            *_lag_pair("air-resonance-IIA"),
        ),
        _speed_figure(
            14,
            "Coupled rotor-body in hover lead-lag damping vs dimensionless rotor angular "
            "velocity, case IIA, β_b = 0.025.",
            "β_b = 0.025 almost doubles the Ω − ω_ζ damping for Ω̄ > 0.9, but the "
            "instability begins at a slightly higher Ω̄ = 0.652.",
            *_lag_pair("air-resonance-IIA", (("blade.precone", _PRECONE),)),
        ),
        _speed_figure(
            15,
            "Coupled rotor-body in hover lead-lag damping vs dimensionless rotor angular "
            "velocity, case IIIA, trailing edge (T) pitch arm.",
            "The pitch-control geometry has a significant effect on air resonance "
            "(trailing-edge arm, no snubber).",
            *_lag_pair("case-III-T", _AIR),
        ),
        _speed_figure(
            16,
            "Coupled rotor-body in hover lead-lag damping vs dimensionless rotor angular "
            "velocity, case IVA, trailing edge (T) pitch arm.",
            "The snubbed case IVA(T) is much less stable than IIIA(T).",
            *_lag_pair("case-IV-T", _AIR),
        ),
        _speed_figure(
            17,
            "Coupled rotor-body on ground lead-lag damping vs dimensionless rotor angular "
            "velocity, case IIB, IIIB(T), IVB(T), nominal, and case IIIB(T), "
            "θ_f = −θ_b = 0.1, β_b = 0.025.",
            "The ground-resonance boundary is insensitive to geometric and pitch-control "
            "parameters; θ_f = −θ_b = 0.1 with β_b = 0.025 raises the damping over the Ω̄ "
            "range at a slight penalty in the boundary crossing.",
            Curve("IIB", "ground-resonance-IIB", mode="regressing lag"),
            Curve("IIIB(T)", "case-III-T", _GROUND, mode="regressing lag"),
            Curve("IVB(T)", "case-IV-T", _GROUND, mode="regressing lag"),
            Curve(
                "IIIB(T), θ_f = −θ_b = 0.1, β_b = 0.025",
                "case-III-T",
                (
                    *_GROUND,
                    ("flexbeam.pitch", 0.1),
                    ("blade.pitch", -0.1),
                    ("blade.precone", _PRECONE),
                ),
                mode="regressing lag",
            ),
        ),
    )
}

# hub-fixed modes chosen by content: the coordinate whose participation names them
_BY_CONTENT = {"lag": "zeta", "torsion": "theta", "flap": "beta"}


# --------------------------------------------------------------------------- data


@dataclass(frozen=True, slots=True, eq=False)
class CurveData:
    """The sweep behind one curve, and its tracked mode.

    Attributes
    ----------
    curve
        The curve's definition.
    result
        The sweep (``None`` when it could not run).
    track
        The mode drawn (``None`` when it could not be found).
    error
        Why the curve is missing (``None`` when drawn).
    """

    curve: Curve
    result: SweepResult | None
    track: Track | None
    error: str | None


def select_mode(result: SweepResult, mode: str) -> Track:
    r"""Return the tracked mode that a curve shows.

    Parameters
    ----------
    result
        A tracked 1-D sweep.
    mode
        ``"lag"``, ``"torsion"``, ``"flap"``; ``"regressing lag"``, ``"progressing
        lag"`` (and likewise for flap, torsion); or any other mode label.

    Returns
    -------
    Track
        The mode's track.

    Raises
    ------
    BearinglessError
        If no track starts with the sweep or none is of the requested whirl.

    Notes
    -----
    A label names a mode by its dominant coordinate at one point, and where modes
    couple (the lag mode gains torsion with pitch, the regressing lag mode coalesces
    with a body mode) it changes along the track. So a mode is chosen by its content
    where the sweep starts (:math:`	heta_{0.75} = 0`, :math:`ar\Omega = 0.5`), and
    followed from there by the tracking:

    * rotating frame: the track with the largest participation of the coordinate
      (``zeta`` for lag, ``theta`` for torsion, ``beta`` for flap);
    * fixed frame, ``"<whirl> <motion>"``: among the tracks on that branch there (the
      regressing branch below 1/rev, the progressing one between 1 and 3/rev), the one
      with the largest participation of the first cyclic coordinates of the motion
      (``zeta_1c + zeta_1s``). The branch is told by frequency, not by label: where the
      regressing lag mode coalesces with a body mode its label is the body's, and a
      stiff flexbeam mode can carry a share of cyclic lag too.

    In the fixed frame the track that carries the requested label at the *last* point
    (the top of a rotor-speed sweep, where the modes are apart) comes first; the rules
    above apply when no single track does. Either way the choice depends on one end
    point only, so a sweep with a finer step chooses the same mode.
    """
    whirl, _, motion = mode.partition(" ")
    if result.frame == "rotating" and mode in _BY_CONTENT:
        names: tuple[str, ...] = (_BY_CONTENT[mode],)
        whirl = ""
    elif result.frame == "fixed" and whirl in _WHIRLS and motion in _BY_CONTENT:
        dof = _BY_CONTENT[motion]
        names = (f"{dof}_1c", f"{dof}_1s")
    else:
        return result.track(mode)
    if result.frame == "fixed":
        # At the top of a rotor-speed sweep the modes are apart and their labels
        # unambiguous; the tracking carries the one labelled so back down through
        # the coalescence, where labels follow the dominant (body) coordinate.
        named = [t for t in result.tracks if t.line == 0 and t.present[-1] and t.labels[-1] == mode]
        if len(named) == 1:
            return named[0]
    best, best_share = None, -1.0
    Omega = _first_rotor_speed(result)
    for t in result.tracks:
        if t.line != 0 or not t.present[0]:
            continue
        if whirl and not _whirl_branch(whirl, float(t.eigenvalues[0].imag), Omega):
            continue
        cols = [i for i, n in enumerate(t.dof_names) if n in names]
        share = float(t.participation[0, cols].sum())
        if share > best_share:
            best, best_share = t, share
    if best is None:
        raise BearinglessError(f"mode {mode!r}: no {whirl or 'such'} mode at the first point")
    return best


_WHIRLS = ("regressing", "progressing")


def _first_rotor_speed(result: SweepResult) -> float:
    """Return Omega [rad/s] at the sweep's first point."""
    for t in result.tracks:
        if t.present[0]:
            return float(t.rotor_speed[0])
    raise BearinglessError("no mode at the sweep's first point")


def _whirl_branch(whirl: str, omega: float, Omega: float) -> bool:
    """Whether a fixed-frame frequency ``omega`` lies on the regressing or progressing branch."""
    if whirl == "regressing":
        return omega < Omega
    return Omega < omega < 3.0 * Omega


def _run_sweep(
    task: tuple[Curve, str, NDArray[np.float64]],
) -> tuple[SweepResult | None, str | None, float]:
    """Run the sweep of one curve (module level, so that it pickles to a worker)."""
    curve, key, values = task
    started = time.perf_counter()
    try:
        result = sweep(curve.config(), {key: values}, link=dict(curve.link))
    except NotImplementedAnalysisError as error:
        return None, f"not implemented: {error}", time.perf_counter() - started
    except BearinglessError as error:
        return None, f"{type(error).__name__}: {error}", time.perf_counter() - started
    return result, None, time.perf_counter() - started


def _curve_data(curve: Curve, result: SweepResult | None, error: str | None) -> CurveData:
    if result is None:
        return CurveData(curve, None, None, error)
    if not result.converged.any():
        first = result.failures[0][2] if result.failures else "no point converged"
        return CurveData(curve, result, None, f"no point converged ({first})")
    try:
        return CurveData(curve, result, select_mode(result, curve.mode), None)
    except BearinglessError as error:
        return CurveData(curve, result, None, str(error))


@dataclass(frozen=True, slots=True, eq=False)
class FigureData:
    """The data of one figure: its curves and how long they took.

    Attributes
    ----------
    figure
        The figure's definition.
    curves
        One :class:`CurveData` per curve, in order.
    elapsed
        Wall time of the sweeps [s] (summed over the curves' workers).
    """

    figure: PaperFigure
    curves: tuple[CurveData, ...]
    elapsed: float

    @property
    def drawn(self) -> tuple[CurveData, ...]:
        """The curves that have a tracked mode."""
        return tuple(c for c in self.curves if c.track is not None)

    @property
    def complete(self) -> bool:
        """Whether every curve has its tracked mode."""
        return len(self.drawn) == len(self.curves)

    def table(self) -> tuple[list[str], list[list[Any]]]:
        """Return the data behind the figure: one row per curve and point.

        Returns
        -------
        tuple
            ``(header, rows)``: ``curve, <key>, status, sigma [1/s], omega [rad/s],
            damping_ratio, frequency_per_rev, label, mac`` (the mode values empty at
            failed points).
        """
        key = self.figure.key
        header = ["curve", key, "status", "sigma", "omega", "damping_ratio"]
        header += ["frequency_per_rev", "label", "mac", "error"]
        rows: list[list[Any]] = []
        for c in self.drawn:
            assert c.result is not None
            assert c.track is not None
            tr = c.track
            where = {int(i): p for p, i in enumerate(tr.points.tolist())}
            for p in c.result.points:
                if p is None:
                    continue
                x = float(c.result.parameters[key][p.index])
                j = where.get(p.index)
                if j is None:
                    rows.append([c.curve.name, x, "failed", *[None] * 6, p.error])
                    continue
                mac = float(tr.mac[j - 1]) if j > 0 else None
                rows.append(
                    [
                        c.curve.name,
                        x,
                        "ok",
                        float(tr.sigma[j]),
                        float(tr.omega[j]),
                        float(tr.damping_ratio[j]),
                        float(tr.frequency_per_rev[j]),
                        tr.labels[j],
                        mac,
                        None,
                    ]
                )
        return header, rows

    def ours(self) -> str:
        """Return what our figure shows, in sentences generated from its numbers.

        Returns
        -------
        str
            Per curve: the trend of ``sigma`` over the range, interior extremes, the
            parameter values where ``sigma = 0`` and failed points; then, for curves of
            the same mode, how often each is more stable than the first.
        """
        if not self.drawn:
            return "nothing to show: " + "; ".join(c.error or "" for c in self.curves)
        key = self.figure.key
        parts = []
        for c in self.drawn:
            assert c.track is not None
            assert c.result is not None
            x = c.track.parameters[key]
            failed = len(c.result.failures)
            parts.append(_describe(c.curve, key, x, c.track.sigma, failed))
        parts += _compare(self.drawn, key)
        return " ".join(parts)


_TEXT_SYMBOLS = {_PITCH: "θ_0.75", _SPEED: "Ω̄"}


def _symbol(key: str) -> tuple[str, str]:
    symbol, unit = describe_key(key)
    return _TEXT_SYMBOLS.get(key, symbol), f" {unit}" if unit else ""


def _number(x: float) -> str:
    return f"{x:.3g}" if abs(x) >= 1e-3 or x == 0 else f"{x:.2e}"


def _describe(curve: Curve, key: str, x: NDArray[Any], sigma: NDArray[Any], failed: int) -> str:
    """One sentence on a curve: trend, extremes, zero crossings, failures."""
    sym, unit = _symbol(key)
    ok = np.isfinite(sigma)
    x, s = np.asarray(x)[ok], np.asarray(sigma)[ok]
    span = float(np.max(s) - np.min(s))
    tol = max(0.05 * float(np.max(np.abs(s))), 1e-3)
    first, last = float(s[0]), float(s[-1])
    if abs(last - first) <= tol:
        trend = f"stays near {_number(first)} 1/s (from {_number(first)} to {_number(last)})"
    else:
        word = "rises" if last > first else "falls"
        trend = f"{word} from {_number(first)} to {_number(last)} 1/s"
    text = (
        f"{curve.name}: {curve.mode} σ {trend} over {sym} = "
        f"{_number(float(x[0]))}..{_number(float(x[-1]))}{unit}"
    )
    lo, hi = int(np.argmin(s)), int(np.argmax(s))
    extremes = []
    if 0 < lo < s.size - 1 and s[lo] < min(first, last) - tol and span > 0:
        extremes.append(f"lowest {_number(float(s[lo]))} at {sym} = {_number(float(x[lo]))}")
    if 0 < hi < s.size - 1 and s[hi] > max(first, last) + tol and span > 0:
        extremes.append(f"highest {_number(float(s[hi]))} at {sym} = {_number(float(x[hi]))}")
    if extremes:
        text += " (" + ", ".join(extremes) + ")"
    crossings = []
    for i in np.flatnonzero(np.sign(s[:-1]) * np.sign(s[1:]) < 0).tolist():
        xc = x[i] - s[i] * (x[i + 1] - x[i]) / (s[i + 1] - s[i])
        side = "below" if s[i] < 0 else "above"
        crossings.append(f"{sym} ≈ {_number(float(xc))}{unit} (unstable {side})")
    if crossings:
        text += "; σ = 0 at " + ", ".join(crossings)
    elif np.all(s < 0):
        text += "; unstable throughout"
    if failed:
        text += f"; {failed} of {failed + s.size} points failed"
    return text + "."


def _compare(drawn: Sequence[CurveData], key: str) -> list[str]:
    """For curves of one mode: at how many common points each beats the first."""
    out = []
    by_mode: dict[str, list[CurveData]] = {}
    for c in drawn:
        by_mode.setdefault(c.curve.mode, []).append(c)
    for curves in by_mode.values():
        if len(curves) < 2:
            continue
        base = curves[0]
        assert base.track is not None
        base_s = dict(
            zip(base.track.parameters[key].tolist(), base.track.sigma.tolist(), strict=True)
        )
        for other in curves[1:]:
            assert other.track is not None
            pairs = [
                (s, base_s[x])
                for x, s in zip(
                    other.track.parameters[key].tolist(), other.track.sigma.tolist(), strict=True
                )
                if x in base_s and math.isfinite(s) and math.isfinite(base_s[x])
            ]
            more = sum(s > b for s, b in pairs)
            out.append(
                f"{other.curve.name} is more stable than {base.curve.name} at {more} of "
                f"{len(pairs)} points."
            )
    return out


def compute_figures(
    numbers: Iterable[int] | None = None,
    *,
    count: int | None = None,
    jobs: int = 1,
    done: Callable[[FigureData], None] | None = None,
) -> list[FigureData]:
    """Run the sweeps of the figures, in parallel over their curves.

    Parameters
    ----------
    numbers
        Figure numbers (default: all of :data:`FIGURES`, 5-17).
    count
        Points per sweep (default: each figure's own).
    jobs
        Local processes, this one included (see :func:`bearingless.sweep.sweep`).
    done
        Called in this process with each figure as soon as all its curves are in.

    Returns
    -------
    list of FigureData
        In the order of ``numbers``; a curve that could not be computed (an analysis
        that is not implemented yet) carries its reason instead of data.

    Notes
    -----
    Curves that differ only in the mode shown (the Omega -+ omega_zeta pair of a
    coupled figure) share one sweep, run once.
    """
    figures = [_figure(n) for n in (sorted(FIGURES) if numbers is None else numbers)]
    tasks: list[tuple[Curve, str, NDArray[np.float64]]] = []
    users: dict[str, list[tuple[int, int]]] = {}  # sweep -> (figure, curve) using it
    sweep_of: dict[tuple[int, int], str] = {}
    for f in figures:
        for i, c in enumerate(f.curves):
            values = f.values(count)
            ident = repr((c.preset, c.settings, c.link, f.key, values.tolist()))
            if ident not in users:
                users[ident] = []
                tasks.append((c, f.key, values))
            users[ident].append((f.number, i))
            sweep_of[f.number, i] = ident
    idents = list(users)
    got: dict[tuple[int, int], CurveData] = {}
    times: dict[str, float] = {}
    out: dict[int, FigureData] = {}

    def collect(result: tuple[int, SweepResult | None, str | None, float]) -> None:
        k, swept, error, elapsed = result
        times[idents[k]] = elapsed
        for number, i in users[idents[k]]:
            got[number, i] = _curve_data(FIGURES[number].curves[i], swept, error)
        for number in {n for n, _ in users[idents[k]]}:
            fig = FIGURES[number]
            if number in out or not all((number, i) in got for i in range(len(fig.curves))):
                continue
            curves = tuple(got[number, i] for i in range(len(fig.curves)))
            elapsed = sum(times[x] for x in {sweep_of[number, i] for i in range(len(curves))})
            out[number] = FigureData(fig, curves, elapsed)
            if done is not None:
                done(out[number])

    _caller_runs(_indexed_sweep, list(enumerate(tasks)), jobs, collect)
    return [out[f.number] for f in figures]


def _indexed_sweep(
    task: tuple[int, tuple[Curve, str, NDArray[np.float64]]],
) -> tuple[int, SweepResult | None, str | None, float]:
    k, sweep_task = task
    return (k, *_run_sweep(sweep_task))


def _figure(number: int) -> PaperFigure:
    if number not in FIGURES:
        raise BearinglessError(
            f"figure {number}: [H79] has Figs. {min(FIGURES)}-{max(FIGURES)} with results"
        )
    return FIGURES[number]


# --------------------------------------------------------------------------- output


def render_figure(data: FigureData) -> Any:
    """Draw a figure: the damping of each curve's tracked mode against the swept key.

    Parameters
    ----------
    data
        The figure's data (at least one curve drawn).

    Returns
    -------
    matplotlib.figure.Figure
        In the paper's style (:func:`bearingless.plots.plot_damping`), titled with the
        figure number and the paper's caption.
    """
    from .plots import plot_damping

    if not data.drawn:
        raise BearinglessError(f"Fig. {data.figure.number}: no curve to draw")
    ax = None
    fig = None
    for c in data.drawn:
        assert c.result is not None
        assert c.track is not None
        fig = plot_damping(c.result, [c.track], key=data.figure.key, names=[c.curve.name], ax=ax)
        ax = fig.axes[0]
    assert fig is not None
    assert ax is not None
    caption = textwrap.fill(
        f"[H79] Fig. {data.figure.number} (our analog): {data.figure.caption}", 90
    )
    ax.set_title(caption, fontsize="small", loc="left")
    return fig


def _figure_csv(data: FigureData) -> str:
    from . import __version__

    buffer = io.StringIO(newline="")
    fig = data.figure
    buffer.write(f"# bearingless {__version__}: our analog of [H79] Fig. {fig.number}\n")
    buffer.write(f"# caption: {fig.caption}\n")
    for i, c in enumerate(data.curves):
        buffer.write(f"# curve {i + 1} {c.curve.name!r}: {c.curve.describe()}\n")
        if c.error:
            buffer.write(f"#   not drawn: {' '.join(c.error.split())}\n")
        if c.result is not None:
            buffer.write("#   resolved configuration:\n")
            for line in dumps_toml(c.result.config).splitlines():
                buffer.write(f"#     {line}".rstrip() + "\n")
    import csv

    from .io import jsonable

    writer = csv.writer(buffer, lineterminator="\n")
    header, rows = data.table()
    writer.writerow(header)
    for row in rows:
        writer.writerow(jsonable(row))
    return buffer.getvalue()


def index_markdown(figures: Sequence[FigureData]) -> str:
    """Return the index page: the figures in order with caption, paper and ours.

    Parameters
    ----------
    figures
        The figures' data.

    Returns
    -------
    str
        Markdown; each figure gets its caption (quoted from [H79]), the image and its
        CSV, the curves' definitions, one line on what the paper found and one on what
        ours shows (generated from the data), or why it is missing.
    """
    from . import __version__

    lines = [
        "# Our analogs of [H79] Figs. 5-17",
        "",
        f"Generated by `bearingless figures` (bearingless {__version__}). [H79]: D. H. "
        'Hodges, "A Theoretical Technique for Analyzing Aeroelastic Stability of '
        "Bearingless Rotors\", AIAA Journal 17(4), 1979. *Paper* summarizes the paper's "
        "text; *Ours* is generated from the data in the CSV next to each figure. Our "
        "configurations are the built-in presets (`docs/presets.md`), not the paper's "
        "(its Ref. 19), so trends, not numbers, are comparable. Each curve is one tracked "
        "mode; σ > 0 is stable.",
    ]
    for data in figures:
        fig = data.figure
        stem = f"fig{fig.number:02d}"
        lines += ["", f"## Fig. {fig.number}", "", f"> {fig.caption} ([H79] Fig. {fig.number})", ""]
        if data.drawn:
            lines += [
                f"![Fig. {fig.number}]({stem}.png)",
                "",
                f"Data: [{stem}.csv]({stem}.csv)",
                "",
            ]
        lines.append("Curves:")
        lines += [f"- {c.curve.name}: {c.curve.describe()}" for c in data.curves]
        lines += ["", f"**Paper:** {fig.found}", ""]
        missing = [c for c in data.curves if c.track is None]
        if data.drawn:
            lines.append(f"**Ours:** {data.ours()}")
        if missing:
            reasons = sorted({" ".join((c.error or "").split()) for c in missing})
            lines += [
                "",
                f"**Not drawn** ({', '.join(c.curve.name for c in missing)}): "
                + "; ".join(reasons),
            ]
    return "\n".join(lines) + "\n"


def write_figures(
    out: str | os.PathLike[str],
    numbers: Iterable[int] | None = None,
    *,
    count: int | None = None,
    jobs: int = 1,
    done: Callable[[FigureData], None] | None = None,
) -> list[FigureData]:
    """Compute the figures and write ``figNN.png``, ``figNN.csv`` and ``index.md``.

    Parameters
    ----------
    out
        Output directory (created if needed).
    numbers
        Figure numbers (default: all, 5-17).
    count
        Points per sweep (default: each figure's own).
    jobs
        Local processes, this one included.
    done
        Called with each figure once it is written.

    Returns
    -------
    list of FigureData
        The figures; one with no curve drawn gets no PNG or CSV, only its reason in the
        index.
    """
    directory = Path(out)
    directory.mkdir(parents=True, exist_ok=True)

    def write(data: FigureData) -> None:
        stem = directory / f"fig{data.figure.number:02d}"
        if data.drawn:
            fig = render_figure(data)
            fig.savefig(stem.with_suffix(".png"), dpi=110)
            write_text(stem.with_suffix(".csv"), _figure_csv(data))
        if done is not None:
            done(data)

    figures = compute_figures(numbers, count=count, jobs=jobs, done=write)
    write_text(directory / "index.md", index_markdown(figures))
    return figures
