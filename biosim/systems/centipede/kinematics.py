"""Closed forms of [centipede] Sec. 4-5: Eq. 3 forward kinematics, its Jacobian, the paper's IK
recursion, and the reduced three-muscle fork (Definition 4), typos corrected (README).

All lengths mm, angles rad, in the paper's frame (y elevation, straight leg along +z).
"""

from __future__ import annotations

import dataclasses
import math
from collections.abc import Callable, Sequence

import numpy as np

#: Relative tip error that stops the IK recursion (eps_p) [C].
IK_TOLERANCE = 1e-6


def forward(phi: Sequence[float], links: Sequence[float]) -> np.ndarray:
    """Tip position of [centipede] Eq. 3.

    x = sin(phi0) S, y = sum l_i sin(c_i), z = cos(phi0) S, with c_i = phi1 + ... + phi_i and
    S = sum l_i cos(c_i).

    Args:
        phi: (phi0, ..., phi4), rad.
        links: (l1, l2, l3, l4), mm.

    Returns:
        (3,) tip position, mm.
    """
    return _forward(np.asarray(phi, dtype=float), np.asarray(links, dtype=float))


def _forward(phi: np.ndarray, ell: np.ndarray) -> np.ndarray:
    """:func:`forward` of float arrays (the body :class:`IKSolver` shares)."""
    c = phi[1:5].cumsum()  # np.cumsum without its dispatch
    s = float(ell @ np.cos(c))
    return np.array([math.sin(phi[0]) * s, float(ell @ np.sin(c)), math.cos(phi[0]) * s])


def jacobian(phi: Sequence[float], links: Sequence[float]) -> np.ndarray:
    """Closed-form 3x5 Jacobian d(tip)/d(Phi) of Eq. 3 (derived; the printed y-row is garbled).

    J[:, 0] = (cos phi0 S, 0, -sin phi0 S); J[:, j] = (-sin phi0 S_j, C_j, -cos phi0 S_j) with
    S_j = sum_{i>=j} l_i sin c_i and C_j = sum_{i>=j} l_i cos c_i.
    """
    return _jacobian(np.asarray(phi, dtype=float), np.asarray(links, dtype=float))


def _jacobian(phi: np.ndarray, ell: np.ndarray) -> np.ndarray:
    """:func:`jacobian` of float arrays (the body :class:`IKSolver` shares)."""
    c = phi[1:5].cumsum()
    ls, lc = ell * np.sin(c), ell * np.cos(c)
    s_tail = ls[::-1].cumsum()[::-1]  # S_j, j = 1..4
    c_tail = lc[::-1].cumsum()[::-1]  # C_j
    s0, c0 = math.sin(phi[0]), math.cos(phi[0])
    J = np.empty((3, 5))
    J[:, 0] = (c0 * c_tail[0], 0.0, -s0 * c_tail[0])
    J[0, 1:] = -s0 * s_tail
    J[1, 1:] = c_tail
    J[2, 1:] = -c0 * s_tail
    return J


def damped_pinv(J: np.ndarray, mu: float) -> np.ndarray:
    """Right pseudo-inverse J^T (J J^T + mu^2 I)^-1 ([centipede] Sec. 5.1, corrected: README)."""
    return J.T @ np.linalg.inv(J @ J.T + mu * mu * np.eye(J.shape[0]))


@dataclasses.dataclass
class IKResult:
    """Outcome of :func:`solve_ik`.

    Attributes:
        phi: (5,) joint angles.
        iterations: recursion steps taken.
        relative_error: |p_ref - FK(phi)| / |p_ref| at the end.
        converged: relative_error < tolerance.
    """

    phi: np.ndarray
    iterations: int
    relative_error: float
    converged: bool


def solve_ik(
    p_ref: np.ndarray,
    phi_start: np.ndarray,
    links: Sequence[float],
    tolerance: float = IK_TOLERANCE,
    max_iterations: int = 50,
    mu: float = 1e-3,
    posture: Callable[[np.ndarray], np.ndarray] | None = None,
) -> IKResult:
    """The paper's IK recursion Phi_{t+1} = Phi_t + J^+ (p_ref - FK(Phi_t)) ([centipede] Sec. 5.1).

    Stops on the relative-error criterion |p_ref - FK| / |p_ref| < tolerance. J^+ is the damped
    right pseudo-inverse; with two redundant joints an optional null-space term
    (I - J^+ J)(posture(Phi) - Phi) chooses among the solutions [C].
    Angles are wrapped to (-pi, pi].

    Args:
        p_ref: (3,) target tip, mm.
        phi_start: (5,) first guess.
        links: (l1..l4).
        tolerance: eps_p.
        max_iterations: cap.
        mu: damping of the pseudo-inverse, mm.
        posture: optional Phi -> preferred Phi for the null-space term.
    """
    phi = np.array(phi_start, dtype=float)
    scale = max(float(np.linalg.norm(p_ref)), 1e-12)
    err = float(np.linalg.norm(p_ref - forward(phi, links))) / scale
    k = 0
    while err >= tolerance and k < max_iterations:
        J = jacobian(phi, links)
        Jp = damped_pinv(J, mu)
        step = Jp @ (p_ref - forward(phi, links))
        if posture is not None:
            step += (np.eye(5) - Jp @ J) @ (posture(phi) - phi)
        phi = np.arctan2(np.sin(phi + step), np.cos(phi + step))
        err = float(np.linalg.norm(p_ref - forward(phi, links))) / scale
        k += 1
    return IKResult(phi, k, err, err < tolerance)


class IKSolver:
    """:func:`solve_ik` for fixed links and settings, with the same arithmetic (the same
    numpy operations on the same values, so the same bits) and less per-call overhead: the
    links array, the damping term and the identity preallocated, FK(Phi) computed once per
    iterate (the recursion evaluates it twice), and LAPACK's inverse called directly.
    :meth:`solve` also returns FK of the solution, the predicted tip.
    """

    def __init__(
        self,
        links: Sequence[float],
        tolerance: float = IK_TOLERANCE,
        max_iterations: int = 50,
        mu: float = 1e-3,
        posture: Callable[[np.ndarray], np.ndarray] | None = None,
    ) -> None:
        self.links = links
        self.tolerance = tolerance
        self.max_iterations = max_iterations
        self.mu = mu
        self.posture = posture
        self._ell = np.asarray(links, dtype=float)
        self._damp = mu * mu * np.eye(3)
        self._eye5 = np.eye(5)

    def forward(self, phi: np.ndarray) -> np.ndarray:
        """:func:`forward` of a float array (the same body)."""
        return _forward(phi, self._ell)

    def jacobian(self, phi: np.ndarray) -> np.ndarray:
        """:func:`jacobian` of a float array (the same body)."""
        return _jacobian(phi, self._ell)

    def damped_pinv(self, J: np.ndarray) -> np.ndarray:
        """:func:`damped_pinv` (same operations)."""
        a = J @ J.T + self._damp
        inv = None
        if _lapack_inv is not None:
            with np.errstate(all="ignore"):
                inv = _lapack_inv(a, signature="d->d")
        if inv is None or not np.isfinite(inv).all():
            inv = np.linalg.inv(a)  # numpy's own checks (a singular matrix raises)
        return J.T @ inv

    def solve(self, p_ref: np.ndarray, phi_start: np.ndarray) -> tuple[IKResult, np.ndarray]:
        """``(solve_ik(p_ref, phi_start, ...), FK(phi))``, bit for bit."""
        phi = np.array(phi_start, dtype=float)
        scale = max(_norm(p_ref), 1e-12)
        tip = self.forward(phi)
        res = p_ref - tip
        err = _norm(res) / scale
        tol, cap, posture = self.tolerance, self.max_iterations, self.posture
        k = 0
        while err >= tol and k < cap:
            J = self.jacobian(phi)
            Jp = self.damped_pinv(J)
            step = Jp @ res
            if posture is not None:
                step += (self._eye5 - Jp @ J) @ (posture(phi) - phi)
            moved = phi + step
            phi = np.arctan2(np.sin(moved), np.cos(moved))
            tip = self.forward(phi)
            res = p_ref - tip
            err = _norm(res) / scale
            k += 1
        return IKResult(phi, k, err, err < tol), tip


def _norm(x: np.ndarray) -> float:
    """``float(np.linalg.norm(x))`` of a 1-D float array (numpy computes sqrt(x . x))."""
    return math.sqrt(float(x.dot(x)))


def solve2(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    """``np.linalg.solve(a, b)`` for a float matrix and vector: the same LAPACK call without
    numpy's wrapper (numpy's own function where it would raise, a singular ``a``)."""
    if _lapack_solve is not None:
        with np.errstate(all="ignore"):
            x = _lapack_solve(a, b, signature="dd->d")
        if np.isfinite(x).all():
            return x
    return np.linalg.solve(a, b)


try:  # the gufuncs behind np.linalg.inv and solve, without their wrappers (same LAPACK calls)
    from numpy.linalg import _umath_linalg

    _lapack_inv, _lapack_solve = _umath_linalg.inv, _umath_linalg.solve1
except (ImportError, AttributeError):  # pragma: no cover - other numpy layouts
    _lapack_inv = _lapack_solve = None


# --- The reduced three-muscle fork ([centipede] Definition 4, Sec. 5.1; corrected, README) ---


def reduced_network_length(lengths: dict[str, float]) -> float:
    """l_xi of Eq. 34 (parallel averages, series sums, Delta-Y), not the printed Eq. 57c.

    Args:
        lengths: element lengths ``b1, b2, c1, c2, d, e1, e2, f1, f2, g, h1, h2, h3`` (mm).
    """
    x = lengths
    lb = (x["b1"] + x["b2"]) / 2
    le = (x["e1"] + x["e2"]) / 2
    lf = (x["f1"] + x["f2"]) / 2
    lh = (x["h1"] + x["h2"] + x["h3"]) / 3
    ldeg = (x["d"] + le + x["g"]) / 2
    la = lb + le + lf
    e1, e2, e3 = lb * le / la, lb * lf / la, le * lf / la
    return e1 + (e2 + ldeg) / 2 + (e3 + lh) / 2


@dataclasses.dataclass(frozen=True)
class Fork:
    """Geometry of the three-muscle fork: l1 horizontal from the pivot, l2 and l_xi collinear.

    Attributes:
        d_s: offset of l1 along the horizontal (mm), derived: l1 - l2 cos theta_rest.
        l1, l2, l_xi: muscle lengths (mm).
    """

    d_s: float
    l1: float
    l2: float
    l_xi: float

    @property
    def u(self) -> float:
        return (self.l1 - self.d_s) / self.l2

    @property
    def theta(self) -> float:
        """theta_xi = arccos((l1 - d_s)/l2)."""
        return math.acos(max(-1.0, min(1.0, self.u)))

    @property
    def point(self) -> np.ndarray:
        """(x_xi, y_xi) = (l2 + l_xi)(cos theta, sin theta)."""
        r = self.l2 + self.l_xi
        return np.array([r * self.u, r * math.sqrt(max(0.0, 1.0 - self.u**2))])


def fork_rest(l1: float, l2: float, theta_rest: float, l_xi: float) -> Fork:
    """The fork at rest: d_s = l1 - l2 cos(theta_rest) (derived: d_s = 0.2151 mm)."""
    return Fork(l1 - l2 * math.cos(theta_rest), l1, l2, l_xi)


def fork_lengths(x: float, y: float, d_s: float, l_xi: float) -> tuple[float, float, float]:
    """Input-muscle lengths (l1, l2, l_xi) that put the fork tip at (x, y).

    The paper's Newton step Lambda_{t+1} = Lambda_t + Q^-1 A cannot be used: (x, y, theta) of
    the fork are dependent (theta = atan2(y, x)), so Q = d(x, y, theta)/d(l1, l2, l_xi) has
    rank 2 everywhere (derived, README). The consistent replacement is the closed
    form: R = |(x, y)|, theta = atan2(y, x), l_xi kept from the passive network, l2 = R - l_xi,
    l1 = d_s + l2 cos(theta).
    """
    r = math.hypot(x, y)
    theta = math.atan2(y, x)
    l2 = r - l_xi
    return d_s + l2 * math.cos(theta), l2, l_xi


def fork_q_matrix(f: Fork) -> np.ndarray:
    """Q = d(x, y, theta)/d(l1, l2, l_xi) of the fork (derived, corrected partials)."""
    u, r = f.u, f.l2 + f.l_xi
    s = math.sqrt(max(1e-300, 1.0 - u * u))
    return np.array(
        [
            [r / f.l2, -u * f.l_xi / f.l2, u],
            [-r * u / (f.l2 * s), s + r * u * u / (f.l2 * s), s],
            [-1.0 / (f.l2 * s), u / (f.l2 * s), 0.0],
        ]
    )


def critical_response(t: np.ndarray, w: float, lam: float) -> np.ndarray:
    """l(t) = W e^(lambda t): the critically damped element started at l'(0) = lambda W."""
    return w * np.exp(lam * np.asarray(t))
