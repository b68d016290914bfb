"""Closed-form results of the link equations of [exo12] Sec. II.B, used by checks and tests."""

from __future__ import annotations

import math

import numpy as np
from scipy.special import ellipk

from biosim.systems.link.params import LinkParams


def compound_pendulum_period(params: LinkParams, amplitude_rad: float = 0.0) -> float:
    """Period of the rigid link about its pole, exact at any amplitude.

    The rigid link obeys J theta'' + m g n l0 sin(theta) = 0 ([exo12] Eq. 17 with l' = 0, angle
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
    """omega = sqrt(3 g / (2 l)) of [exo12] Eq. 21 (uniform rod, rad/s)."""
    return math.sqrt(1.5 * gravity_m_per_s2 / length_m)


def static_length_change(params: LinkParams, angle_from_vertical_rad: float = 0.0) -> float:
    """l - l0 at rest: k (l - l0) = m g n cos(theta) ([exo12] Eq. 18 with l'' = phi' = 0).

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


def required_hinge_moment(
    p: LinkParams,
    theta: np.ndarray,
    rate: np.ndarray,
    acc: np.ndarray,
    dl: np.ndarray,
    dl_rate: np.ndarray,
    end_mass_kg: float = 0.0,
) -> np.ndarray:
    """Pole moment M that makes the link follow theta(t), l(t) ([exo12] Eq. 17, corrected).

    M = (I + m n^2 l^2 + m_e l^2) theta'' + 2 (m n^2 + m_e) l l' theta'
        + (m n + m_e) g l sin(theta) + c_h theta',

    with l = l0 + dl, the COM at n l and an end marker m_e at l (theta from the downward
    vertical). The rigid link is dl = 0 ([exo12] Eq. 19).
    """
    n, m, g = p.com_ratio, p.mass_kg, p.gravity_m_per_s2
    ell = p.rest_length_m + np.asarray(dl)
    inertia = p.inertia_com_kg_m2 + (m * n**2 + end_mass_kg) * ell**2
    return (
        inertia * acc
        + 2 * (m * n**2 + end_mass_kg) * ell * dl_rate * rate
        + (m * n + end_mass_kg) * g * ell * np.sin(theta)
        + p.hinge_damping_n_m_s_per_rad * rate
    )


def required_com_axial_force(
    p: LinkParams,
    theta: np.ndarray,
    rate: np.ndarray,
    dl: np.ndarray,
    dl_rate: np.ndarray,
    dl_acc: np.ndarray,
) -> np.ndarray:
    """Axial force along the COM slide that makes the COM follow r = n l(t) (N, outward).

    Radial Newton equation of the COM in the rotating link:
    m (r'' - r theta'^2) = Q + m g cos(theta) - (k / n^2) s - (c / n^2) s', with s = n dl,
    so Q = m (r'' - r theta'^2) - m g cos(theta) + (k / n^2) s + (c / n^2) s'.
    """
    n, m, g = p.com_ratio, p.mass_kg, p.gravity_m_per_s2
    r = n * (p.rest_length_m + np.asarray(dl))
    s, s_rate, r_acc = n * np.asarray(dl), n * np.asarray(dl_rate), n * np.asarray(dl_acc)
    return (
        m * (r_acc - r * rate**2)
        - m * g * np.cos(theta)
        + p.stiffness_n_per_m / n**2 * s
        + p.length_damping_n_s_per_m / n**2 * s_rate
    )
