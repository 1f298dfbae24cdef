r"""Closed-form and published reference values for the tests, each with its source.

Nothing here calls bearingless: an oracle that shares code with what it checks checks
nothing. Others may append; keep one function or table per source, with the citation
and the equation in its docstring.
"""

from __future__ import annotations

import math

import numpy as np
from numpy.typing import NDArray
from scipy.linalg import expm
from scipy.optimize import brentq
from scipy.special import ellipe, ellipeinc, ellipk, ellipkinc

Array = NDArray[np.float64]

# --------------------------------------------------------------------------- elastica

#: K. E. Bisshopp and D. C. Drucker, "Large deflection of cantilever beams", Quarterly of
#: Applied Mathematics 3(3), 272-275, 1945, Table I: inextensible cantilever under a dead
#: tip load P perpendicular to its undeformed axis. Key: P l^2 / EI; value: (tip
#: deflection along P, axial shortening), both divided by l, 5 decimals as printed.
BISSHOPP_DRUCKER_1945: dict[float, tuple[float, float]] = {
    1.0: (0.30172, 0.05643),
    2.0: (0.49346, 0.16064),
}


def elastica_tip_load(load: float) -> tuple[float, float, float]:
    r"""Return ``(delta/l, shortening/l, tip slope alpha [rad])`` of the loaded elastica.

    Inextensible, unshearable cantilever of length ``l`` and bending stiffness ``EI``
    under a dead tip force ``P`` perpendicular to its undeformed axis, ``load = P l^2/EI``.

    Notes
    -----
    The exact solution in elliptic integrals (Bisshopp and Drucker 1945, Eqs. (6)-(10);
    R. Frisch-Fay, *Flexible Bars*, Butterworths, 1962, Sec. 3.2). With the slope
    ``theta(s)``, :math:`EI\theta'' + P\cos\theta = 0`, ``theta(0) = 0``,
    ``theta'(l) = 0``, the substitution :math:`1 + \sin\theta = 2k^2\sin^2\varphi`
    gives, with :math:`k^2 = (1 + \sin\alpha)/2` and :math:`\sin\varphi_0 = 1/(\sqrt2 k)`,

    .. math::
        \sqrt{P l^2/EI} = K(k) - F(\varphi_0, k), \quad
        \frac{\delta}{l} = 1 - \frac{2\,[E(k) - E(\varphi_0, k)]}{K(k) - F(\varphi_0, k)},
        \quad \frac{x_{tip}}{l} = \sqrt{\frac{2\sin\alpha}{P l^2/EI}}.

    ``scipy.special`` takes the parameter ``m = k^2``. The tip slope is found by
    ``brentq`` to 1e-15.
    """
    root_load = math.sqrt(load)

    def parts(alpha: float) -> tuple[float, float, float]:
        m = 0.5 * (1.0 + math.sin(alpha))
        phi0 = math.asin(1.0 / math.sqrt(2.0 * m))
        span_f = float(ellipk(m) - ellipkinc(phi0, m))
        span_e = float(ellipe(m) - ellipeinc(phi0, m))
        return m, span_f, span_e

    alpha = brentq(lambda a: parts(a)[1] - root_load, 1e-12, 0.5 * math.pi - 1e-12, xtol=1e-15)
    _, span_f, span_e = parts(alpha)
    delta = 1.0 - 2.0 * span_e / span_f
    x_tip = math.sqrt(2.0 * math.sin(alpha) / load)
    return delta, 1.0 - x_tip, alpha


# --------------------------------------------------------------------------- end couple


def circular_arc_tip(b: float) -> tuple[float, float]:
    r"""Return the tip ``(x/l, z/l)`` of a cantilever bent by an end couple, ``b = M l/EI``.

    Notes
    -----
    Under a pure end moment the curvature is uniform, ``M/EI``, so the beam is a
    circular arc subtending ``b`` (Euler, 1744; any strength-of-materials text, e.g.
    S. P. Timoshenko and J. M. Gere, *Theory of Elastic Stability*, 2nd ed., 1961,
    Sec. 7.6):

    .. math:: x = l \sin b / b, \qquad z = l (1 - \cos b) / b.
    """
    if b == 0.0:
        return 1.0, 0.0
    return math.sin(b) / b, (1.0 - math.cos(b)) / b


def helix_under_end_couple(
    C_root: Array, moment: Array, stiffness: float, length: float
) -> tuple[Array, Array]:
    r"""Return ``(r_tip, C_hub_tip)`` of an isotropic rod under a dead end couple.

    The rod has ``EI_flap = EI_lag = GJ = stiffness`` [N m^2], is inextensible (no
    force acts, so extensibility does not enter), and starts straight along
    ``C_root e1``; ``moment`` [N m] is the end couple in hub components.

    Notes
    -----
    With no force the internal moment is ``M`` everywhere and the material curvature
    :math:`\kappa = C^T M / B` satisfies :math:`(C^T M)' = -[\kappa]_\times C^T M = 0`,
    so it is constant, :math:`\kappa = C_0^T M / B`: the rod is a circular helix
    (G. Kirchhoff 1859; A. E. H. Love, *A Treatise on the Mathematical Theory of
    Elasticity*, 4th ed., 1927, Ch. XIX), with

    .. math:: C(l) = C_0 \exp(l[\kappa]_\times), \qquad
              r(l) = C_0 \int_0^l \exp(s[\kappa]_\times)\, ds\; e_1,

    the integral evaluated in closed form through the 4x4 augmented exponential
    (Van Loan, IEEE Trans. Autom. Control 23, 1978).
    """
    kappa = C_root.T @ moment / stiffness
    S = np.array(
        [[0.0, -kappa[2], kappa[1]], [kappa[2], 0.0, -kappa[0]], [-kappa[1], kappa[0], 0.0]]
    )
    aug = np.zeros((4, 4))
    aug[0:3, 0:3] = S * length
    aug[0:3, 3] = np.array([1.0, 0.0, 0.0]) * length
    E = expm(aug)
    return C_root @ E[0:3, 3], C_root @ E[0:3, 0:3]


# --------------------------------------------------------------------------- tension


def tensioned_cantilever_flexibilities(
    tension: float, stiffness: float, length: float
) -> tuple[float, float, float]:
    r"""Return the tip flexibilities of a cantilever under axial tension ``T``.

    Returns ``(w/Q [m/N], w/M0 = theta/Q [1/N], theta/M0 [1/(N m)])`` for a small
    transverse tip force ``Q`` and tip couple ``M0`` in one bending plane, ``EI =
    stiffness`` [N m^2], ``l = length`` [m].

    Notes
    -----
    Linearized about the straight tensioned beam, :math:`EI w'''' - T w'' = 0`
    (beam-column with a tensile axial force: S. P. Timoshenko and J. M. Gere, *Theory of
    Elastic Stability*, 2nd ed., 1961, Secs. 1.10-1.11, with ``k -> i k``), ``w(0) =
    w'(0) = 0``; with :math:`k = \sqrt{T/EI}`,

    .. math::
        \frac{w}{Q} = \frac{l - \tanh(kl)/k}{T}, \quad
        \frac{w}{M_0} = \frac{\theta}{Q} = \frac{1 - \operatorname{sech}(kl)}{T}, \quad
        \frac{\theta}{M_0} = \frac{\tanh(kl)}{EI\,k},

    and at ``T = 0`` the Euler-Bernoulli values ``l^3/3EI, l^2/2EI, l/EI``. For
    ``kl < 1e-3`` the two-term series is used (relative error below 1e-12).
    """
    if tension < 0.0:
        raise ValueError(f"tension = {tension!r} N: must be >= 0")
    kl = math.sqrt(tension / stiffness) * length
    l3, l2, l1 = length**3 / stiffness, length**2 / stiffness, length / stiffness
    if kl < 1e-3:
        x = kl * kl
        return l3 * (1 / 3 - 2 * x / 15), l2 * (1 / 2 - 5 * x / 24), l1 * (1 - x / 3)
    return (
        l3 * (1.0 - math.tanh(kl) / kl) / kl**2,
        l2 * (1.0 - 1.0 / math.cosh(kl)) / kl**2,
        l1 * math.tanh(kl) / kl,
    )


# --------------------------------------------------------------------------- tapered beam


def tapered_end_couple_rotation(
    moment: float, ei_root: float, ei_tip: float, length: float
) -> float:
    r"""Return the tip rotation [rad] of a beam with ``EI`` linear in ``s`` under an end couple.

    Notes
    -----
    The curvature is ``M / EI(s)`` with :math:`EI(s) = EI_0 + (EI_1 - EI_0) s/l`, so

    .. math:: \theta_{tip} = \int_0^l \frac{M}{EI(s)} ds
              = \frac{M l}{EI_1 - EI_0} \ln\frac{EI_1}{EI_0}.
    """
    if ei_tip == ei_root:
        return moment * length / ei_root
    return moment * length / (ei_tip - ei_root) * math.log(ei_tip / ei_root)
