"""Closed-form results of the paper's link equations (001 Sec. II.B), used by checks and tests."""

from __future__ import annotations

import math

import numpy as np
from scipy.special import ellipk

from biosim.systems.link.params import LinkParams


def compound_pendulum_period(params: LinkParams, amplitude_rad: float = 0.0) -> float:
    """Period of the rigid link about its pole, exact at any amplitude.

    The rigid link obeys J theta'' + m g n l0 sin(theta) = 0 (001 Eq. 17 with l' = 0, angle
    from the vertical). Its period is 4 sqrt(J / (m g n l0)) K(sin^2(amplitude/2)), which
    tends to 2 pi sqrt(J / (m g n l0)) for small amplitude; for a uniform rod
    (J = m l0^2 / 3, n = 1/2) that is 2 pi / omega with omega of Eq. 21.

    Args:
        params: link parameters.
        amplitude_rad: swing amplitude from the vertical.
    """
    p = params
    omega0 = math.sqrt(
        p.mass_kg * p.gravity_m_per_s2 * p.com_ratio * p.rest_length_m / p.pole_inertia_kg_m2
    )
    return 4.0 / omega0 * float(ellipk(math.sin(amplitude_rad / 2.0) ** 2))


def uniform_rod_omega(length_m: float, gravity_m_per_s2: float = 9.81) -> float:
    """omega = sqrt(3 g / (2 l)) of 001 Eq. 21 (uniform rod, rad/s)."""
    return math.sqrt(1.5 * gravity_m_per_s2 / length_m)


def static_length_change(params: LinkParams, angle_from_vertical_rad: float = 0.0) -> float:
    """l - l0 at rest: k (l - l0) = m g n cos(theta) (001 Eq. 18 with l'' = phi' = 0).

    The spring acts on the whole length l while the load sits at n*l, so the stretch is
    n m g / k, not m g / k.
    """
    p = params
    return (
        p.mass_kg
        * p.gravity_m_per_s2
        * p.com_ratio
        * math.cos(angle_from_vertical_rad)
        / p.stiffness_n_per_m
    )


def oscillation_period(time: np.ndarray, angle: np.ndarray, centre: float = 0.0) -> float:
    """Mean period from upward zero crossings of ``angle - centre`` (linear interpolation).

    Returns NaN when fewer than two crossings exist.
    """
    x = np.asarray(angle) - centre
    idx = np.nonzero((x[:-1] < 0) & (x[1:] >= 0))[0]
    if len(idx) < 2:
        return math.nan
    t = time[idx] - x[idx] * (time[idx + 1] - time[idx]) / (x[idx + 1] - x[idx])
    return float(np.mean(np.diff(t)))
