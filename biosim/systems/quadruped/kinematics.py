"""Closed forms of the C-leg ([cleg] Sec. 2.2): geometry and the stiffness law."""

from __future__ import annotations

import math
import warnings

import numpy as np

from biosim.systems.quadruped.params import PSI_RANGE_RAD, QuadrupedParams


def chord_length(params: QuadrupedParams, psi_rad: float) -> float:
    """Knee-to-contact chord of the uncompressed C: 2 r_l cos(psi) (Thales; derived, see README)."""
    return 2.0 * params.c_leg_radius_m * math.cos(psi_rad)


def stiffness_factor(params: QuadrupedParams, psi_rad: float) -> float:
    """k_eff(psi) / k, the C's own stiffness variation (appendage factor excluded).

    ``consistent``: cos(c psi) [C]. ``as_published``: cos(C (psi + psi0)) of the
    [cleg] Sec. 2.2 back-stance Lagrangian, clamped at 0 because it turns negative inside the sweep
    (derived, see README); :func:`check_published_law` warns about it once per model.
    """
    if params.stiffness_law == "consistent":
        return math.cos(params.consistent_law_c * psi_rad)
    return max(0.0, math.cos(params.published_law_c * (psi_rad + params.published_law_psi0_rad)))


def effective_stiffness(params: QuadrupedParams, psi_rad: float, appendage: float = 1.0) -> float:
    """k_eff along the chord of one physical leg (N/m): k * appendage * stiffness_factor."""
    return params.leg_stiffness_n_per_m * appendage * stiffness_factor(params, psi_rad)


def slide_stiffness_factor(params: QuadrupedParams, psi_rad: float, appendage: float) -> float:
    """ctrl of the chord-spring actuator: appendage * factor(psi) * cos^2(psi).

    The slide moves the arc along its diameter, at psi to the chord, so a slide compression s
    shortens the chord by s cos(psi); a chord stiffness k_eff is a slide stiffness
    k_eff cos^2(psi) (the same potential 1/2 k_eff (s cos psi)^2).
    """
    c = math.cos(psi_rad)
    return appendage * stiffness_factor(params, psi_rad) * c * c


def check_published_law(params: QuadrupedParams) -> float:
    """Warn when the printed law is negative inside the stance sweep; return its minimum."""
    psi = np.linspace(-PSI_RANGE_RAD, PSI_RANGE_RAD, 2001)
    raw = np.cos(params.published_law_c * (psi + params.published_law_psi0_rad))
    lowest = float(raw.min())
    if params.stiffness_law == "as_published" and lowest < 0:
        frac = float(np.mean(raw < 0))
        warnings.warn(
            f"quadruped: the printed stiffness law k cos({params.published_law_c:g} (psi + "
            f"{params.published_law_psi0_rad:g})) is negative on {100 * frac:.0f} % of the "
            f"stance sweep (down to {lowest:.3f} k); it is clamped at 0 there",
            UserWarning,
            stacklevel=2,
        )
    return lowest


def home_body_position(
    params: QuadrupedParams,
    theta: float = 0.0,
    theta1: float = 0.0,
    theta2: float = 0.0,
    psi: float = 0.0,
    incline: float = 0.0,
) -> tuple[float, float]:
    """Body COM from the back toe, [cleg] Sec. 2.2 back-stance position formula.

    X_b = L cos(a) + l1 sin(theta1 - a) - 2 r cos(psi) sin(theta2 - theta1 + a),
    Y_b = L sin(a) + l1 cos(theta1 - a) + 2 r cos(psi) cos(theta2 - theta1 + a),
    with a = theta + theta_p.
    """
    p = params
    a = theta + incline
    chord = chord_length(p, psi)
    x = p.half_spacing_m * math.cos(a) + p.link1_length_m * math.sin(theta1 - a)
    x -= chord * math.sin(theta2 - theta1 + a)
    y = p.half_spacing_m * math.sin(a) + p.link1_length_m * math.cos(theta1 - a)
    y += chord * math.cos(theta2 - theta1 + a)
    return x, y


def arc_centroid_offset(params: QuadrupedParams) -> float:
    """Distance of the arc's centroid from the circle centre, toward mid-arc: r sin(b)/b."""
    b = params.c_leg_arc_half_angle_rad
    return params.c_leg_radius_m * math.sin(b) / b


def contact_geometry(
    knee: np.ndarray, centre: np.ndarray, radius: float, normal: np.ndarray, tangent: np.ndarray
) -> tuple[float, float, np.ndarray]:
    """psi, chord length and contact point of a C standing on a plane.

    The contact point P is the circle's point nearest the plane: centre - r n. psi is the
    chord's angle from the plane normal, negative while the knee is behind P (touchdown) and
    positive after it has vaulted over (lift-off), as in [cleg] Table 2's -0.8722 .. +0.8722.

    Args:
        knee, centre: world positions (3,) of the knee and the C's centre.
        radius: r_l.
        normal, tangent: unit plane normal and forward tangent (3,).
    """
    p = centre - radius * normal
    kp = knee - p
    psi = math.atan2(float(kp @ tangent), float(kp @ normal))
    return psi, float(np.linalg.norm(kp)), p


def contact_psi(
    knee: np.ndarray, centre: np.ndarray, radius: float, normal: np.ndarray, tangent: np.ndarray
) -> float:
    """psi of :func:`contact_geometry` alone (the controller's per-step quantity)."""
    kp = knee - (centre - radius * normal)
    return math.atan2(float(kp @ tangent), float(kp @ normal))


def slope_frame(incline_rad: float) -> tuple[np.ndarray, np.ndarray]:
    """(normal, tangent) of the slope: the +x direction tilted up by the incline."""
    c, s = math.cos(incline_rad), math.sin(incline_rad)
    return np.array([-s, 0.0, c]), np.array([c, 0.0, s])
