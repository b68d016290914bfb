"""The paper's own method, in numpy: chain kinematics with rotation matrices and the inverse
dynamics in body coordinates with a constraint Jacobian and Lagrange multipliers
([child] Eqs. 1-22 and 61-79, in the corrected least-squares form of the README).

This is an independent check of MuJoCo's reaction forces: it reads only the model's
geometry and mass data (body offsets, joint axes, masses, COMs, inertias) and computes
everything else itself.

Body coordinates. Each of the 16 moving bodies k has the coordinates (r_Ck, theta_k): its
COM position and an orientation. The paper uses Euler parameters (7 entries per body);
here the orientation's velocity and acceleration are the angular velocity omega_k and
acceleration alpha_k in world axes (the Euler-parameter rates are p' = 1/2 G^T omega, an
exact change of variables), so per body q' = (v_Ck, omega_k) (6 entries) and

    M = diag(m_k I3, I_k)   (I_k = R_k I_body R_k^T),
    Q_a = (m_k g, -omega_k x I_k omega_k)   (gravity and the gyroscopic term).

Constraints, per joint k between its parent p (or the ground) and body k at the joint
point x_k: 3 rows keep x_k common to both bodies, 2 rows keep the relative rotation about
the joint axis only, and 1 driving row imposes the measured angle q_k(t) ([child]: the
motion laws q1..q16). With all 16 joints driven the Jacobian J (96 x 96) is square, and

    M q'' + J^T lambda = Q_a   =>   lambda = (J J^T)^-1 J (Q_a - M q'')

(the paper's Eq. 77 inverts the non-square J and writes J lambda; corrected as in the
README). The force that the parent exerts on body k through joint k is -lambda_k (position
rows) and the moment about x_k is -lambda_k (rotation rows), in world axes.
"""

from __future__ import annotations

import dataclasses

import mujoco
import numpy as np


@dataclasses.dataclass(frozen=True)
class Chain:
    """Geometry and mass data of a serial chain of hinges (one joint per body).

    Attributes:
        parent: index of each body's parent body (-1: the ground).
        offset: (n, 3) body origin in its parent's frame at q = 0.
        rot0: (n, 3, 3) body frame in its parent's frame at q = 0.
        axis: (n, 3) joint axis in the body frame (joint at the body origin).
        mass: (n,) masses.
        com: (n, 3) COM in the body frame.
        inertia: (n, 3, 3) inertia about the COM in the body frame.
        gravity: (3,) gravitational acceleration.
        joint_names: joint name of each body.
    """

    parent: np.ndarray
    offset: np.ndarray
    rot0: np.ndarray
    axis: np.ndarray
    mass: np.ndarray
    com: np.ndarray
    inertia: np.ndarray
    gravity: np.ndarray
    joint_names: tuple[str, ...]


def _quat_mat(q: np.ndarray) -> np.ndarray:
    out = np.zeros(9)
    mujoco.mju_quat2Mat(out, np.asarray(q, dtype=float))
    return out.reshape(3, 3)


def chain_from_model(model: mujoco.MjModel, joints: tuple[str, ...]) -> Chain:
    """Read a serial hinge chain's data (``joints`` in chain order) from a compiled model.

    Raises:
        ValueError: a joint is not a hinge at its body's origin, or the bodies do not form
            a chain in that order.
    """
    n = len(joints)
    bids = []
    for name in joints:
        j = model.joint(name)
        if int(j.type[0]) != int(mujoco.mjtJoint.mjJNT_HINGE) or np.any(j.pos != 0):
            raise ValueError(f"{name}: expected a hinge at its body's origin")
        bids.append(int(j.bodyid[0]))
    parent = np.full(n, -1)
    for k, b in enumerate(bids):
        pb = int(model.body_parentid[b])
        if pb != 0:
            if pb not in bids:
                raise ValueError(f"{joints[k]}: parent body not in the chain")
            parent[k] = bids.index(pb)
    inertia = np.zeros((n, 3, 3))
    for k, b in enumerate(bids):
        ri = _quat_mat(model.body_iquat[b])
        inertia[k] = ri @ np.diag(model.body_inertia[b]) @ ri.T
    return Chain(
        parent=parent,
        offset=np.array([model.body_pos[b] for b in bids]),
        rot0=np.array([_quat_mat(model.body_quat[b]) for b in bids]),
        axis=np.array([model.jnt_axis[model.joint(nm).id] for nm in joints]),
        mass=np.array([model.body_mass[b] for b in bids]),
        com=np.array([model.body_ipos[b] for b in bids]),
        inertia=inertia,
        gravity=np.array(model.opt.gravity),
        joint_names=tuple(joints),
    )


def _cross(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    """``np.cross`` of two 3-vectors: the same products and differences, so the same bits,
    without its axis handling (which costs about 30 times the arithmetic)."""
    a0, a1, a2 = a.tolist()
    b0, b1, b2 = b.tolist()
    return np.array([a1 * b2 - a2 * b1, a2 * b0 - a0 * b2, a0 * b1 - a1 * b0])


_EYE3 = np.eye(3)
_NEG_EYE3 = -np.eye(3)
_ZERO3 = np.zeros(3)
#: K and K K of each unit axis seen (a joint's axis is fixed; Rodrigues needs both).
_AXIS_CACHE: dict[bytes, tuple[np.ndarray, np.ndarray]] = {}


def _rot(axis: np.ndarray, angle: float) -> np.ndarray:
    """Rotation matrix about a unit ``axis`` (Rodrigues)."""
    key = np.asarray(axis, dtype=float).tobytes()
    hit = _AXIS_CACHE.get(key)
    if hit is None:
        a = axis / np.linalg.norm(axis)
        k = _skew(a)
        hit = _AXIS_CACHE[key] = (k, k @ k)
    k, kk = hit
    return _EYE3 + np.sin(angle) * k + (1.0 - np.cos(angle)) * kk


def _skew(w: np.ndarray) -> np.ndarray:
    """The skew-symmetric matrix of (w_x, w_y, w_z) ([child] Eq. 52, corrected)."""
    return np.array([[0.0, -w[2], w[1]], [w[2], 0.0, -w[0]], [-w[1], w[0], 0.0]])


@dataclasses.dataclass(frozen=True)
class ChainState:
    """World-frame kinematics of every body (arrays over the n bodies).

    Attributes:
        rot: (n, 3, 3) orientations; origin: (n, 3) joint points x_k; com: (n, 3) COMs;
        omega, alpha: (n, 3) angular velocity and acceleration; acc_com: (n, 3) COM
        accelerations; axis: (n, 3) joint axes in world axes.
    """

    rot: np.ndarray
    origin: np.ndarray
    com: np.ndarray
    omega: np.ndarray
    alpha: np.ndarray
    acc_com: np.ndarray
    axis: np.ndarray


def kinematics(chain: Chain, q: np.ndarray, qd: np.ndarray, qdd: np.ndarray) -> ChainState:
    """Recursive rotation-matrix kinematics from the ground ([child] Eqs. 1-22).

    A_{0,k} = A_{0,p} A0_k R(axis_k, q_k); omega_k = omega_p + u_k q'_k;
    alpha_k = alpha_p + u_k q''_k + omega_p x u_k q'_k; accelerations of points by
    a = a_ref + alpha x r + omega x (omega x r).
    """
    n = len(chain.mass)
    rot, origin, com = np.zeros((n, 3, 3)), np.zeros((n, 3)), np.zeros((n, 3))
    omega, alpha, acc_o, acc_c, u = (np.zeros((n, 3)) for _ in range(5))
    for k in range(n):
        p = chain.parent[k]
        if p < 0:
            rp, xp, wp, ap, aop = _EYE3, _ZERO3, _ZERO3, _ZERO3, _ZERO3
        else:
            rp, xp, wp, ap, aop = rot[p], origin[p], omega[p], alpha[p], acc_o[p]
        r_rel = rp @ chain.offset[k]
        origin[k] = xp + r_rel
        acc_o[k] = aop + _cross(ap, r_rel) + _cross(wp, _cross(wp, r_rel))
        base = rp @ chain.rot0[k]
        u[k] = base @ chain.axis[k]
        rot[k] = base @ _rot(chain.axis[k], q[k])
        omega[k] = wp + u[k] * qd[k]
        alpha[k] = ap + u[k] * qdd[k] + _cross(wp, u[k]) * qd[k]
        rc = rot[k] @ chain.com[k]
        com[k] = origin[k] + rc
        acc_c[k] = acc_o[k] + _cross(alpha[k], rc) + _cross(omega[k], _cross(omega[k], rc))
    return ChainState(rot, origin, com, omega, alpha, acc_c, u)


def constraint_jacobian(chain: Chain, state: ChainState) -> np.ndarray:
    """J (6n x 6n) of the joint and driving constraints in the body velocities (v_C, omega).

    Rows 6k..6k+2 (joint point common): v_Ck + omega_k x (x_k - C_k) - [same for parent];
    rows 6k+3..6k+5 (relative rotation: 2 joint rows + 1 driving row, expressed in world
    axes): omega_k - omega_p.
    """
    n = len(chain.mass)
    jac = np.zeros((6 * n, 6 * n))
    for k in range(n):
        r = slice(6 * k, 6 * k + 3)
        rr = slice(6 * k + 3, 6 * k + 6)
        dk = state.origin[k] - state.com[k]
        jac[r, 6 * k : 6 * k + 3] = _EYE3
        jac[r, 6 * k + 3 : 6 * k + 6] = -_skew(dk)
        jac[rr, 6 * k + 3 : 6 * k + 6] = _EYE3
        p = chain.parent[k]
        if p >= 0:
            dp = state.origin[k] - state.com[p]
            jac[r, 6 * p : 6 * p + 3] = _NEG_EYE3
            jac[r, 6 * p + 3 : 6 * p + 6] = _skew(dp)
            jac[rr, 6 * p + 3 : 6 * p + 6] = _NEG_EYE3
    return jac


def connection_wrenches(
    chain: Chain, q: np.ndarray, qd: np.ndarray, qdd: np.ndarray
) -> tuple[np.ndarray, np.ndarray]:
    """Force and moment that each body's parent (or the ground) exerts on it through its joint.

    Returns:
        ``(force (n, 3), moment about the joint point (n, 3))``, N and N m, world axes.
    """
    s = kinematics(chain, q, qd, qdd)
    n = len(chain.mass)
    mass_matrix = np.zeros((6 * n, 6 * n))
    qa = np.zeros(6 * n)
    qacc = np.zeros(6 * n)
    for k in range(n):
        ik = s.rot[k] @ chain.inertia[k] @ s.rot[k].T
        mass_matrix[6 * k : 6 * k + 3, 6 * k : 6 * k + 3] = chain.mass[k] * _EYE3
        mass_matrix[6 * k + 3 : 6 * k + 6, 6 * k + 3 : 6 * k + 6] = ik
        qa[6 * k : 6 * k + 3] = chain.mass[k] * chain.gravity
        qa[6 * k + 3 : 6 * k + 6] = -_cross(s.omega[k], ik @ s.omega[k])
        qacc[6 * k : 6 * k + 3] = s.acc_com[k]
        qacc[6 * k + 3 : 6 * k + 6] = s.alpha[k]
    jac = constraint_jacobian(chain, s)
    lam = np.linalg.solve(jac @ jac.T, jac @ (qa - mass_matrix @ qacc))
    lam = lam.reshape(n, 6)
    return -lam[:, :3], -lam[:, 3:]


def _cross_rows(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    """:func:`_cross` of stacked 3-vectors (..., 3), the same products and differences."""
    out = np.empty(np.broadcast_shapes(a.shape, b.shape))
    out[..., 0] = a[..., 1] * b[..., 2] - a[..., 2] * b[..., 1]
    out[..., 1] = a[..., 2] * b[..., 0] - a[..., 0] * b[..., 2]
    out[..., 2] = a[..., 0] * b[..., 1] - a[..., 1] * b[..., 0]
    return out


def _skew_rows(w: np.ndarray) -> np.ndarray:
    """:func:`_skew` of stacked 3-vectors (m, 3) -> (m, 3, 3), the same entries."""
    out = np.zeros((len(w), 3, 3))
    out[:, 0, 1], out[:, 0, 2] = -w[:, 2], w[:, 1]
    out[:, 1, 0], out[:, 1, 2] = w[:, 2], -w[:, 0]
    out[:, 2, 0], out[:, 2, 1] = -w[:, 1], w[:, 0]
    return out


def connection_wrenches_many(
    chain: Chain, q: np.ndarray, qd: np.ndarray, qdd: np.ndarray
) -> tuple[np.ndarray, np.ndarray]:
    """:func:`connection_wrenches` of m states at once (q, qd, qdd of shape (m, n)): the
    kinematics for all states together, body by body, with the per-state arithmetic (the
    same products, sums and matrix products in the same order, so each state's result is
    :func:`connection_wrenches`' to the bit); the 6n x 6n solve per state.

    Returns:
        ``(force (m, n, 3), moment (m, n, 3))``.
    """
    q, qd, qdd = (np.asarray(x, dtype=float) for x in (q, qd, qdd))
    m, n = q.shape
    rot, origin, com = np.zeros((n, m, 3, 3)), np.zeros((n, m, 3)), np.zeros((n, m, 3))
    omega, alpha, acc_o, acc_c, u = (np.zeros((n, m, 3)) for _ in range(5))
    ground = np.tile(_EYE3, (m, 1, 1)), np.zeros((m, 3))
    for k in range(n):
        p = chain.parent[k]
        if p < 0:
            rp, xp, wp, ap, aop = ground[0], ground[1], ground[1], ground[1], ground[1]
        else:
            rp, xp, wp, ap, aop = rot[p], origin[p], omega[p], alpha[p], acc_o[p]
        r_rel = np.matmul(rp, chain.offset[k])
        origin[k] = xp + r_rel
        acc_o[k] = aop + _cross_rows(ap, r_rel) + _cross_rows(wp, _cross_rows(wp, r_rel))
        base = np.matmul(rp, chain.rot0[k])
        u[k] = np.matmul(base, chain.axis[k])
        _rot(chain.axis[k], 0.0)  # fills the axis cache
        kk_k, kk_kk = _AXIS_CACHE[np.asarray(chain.axis[k], dtype=float).tobytes()]
        angle = q[:, k, None, None]
        rot[k] = np.matmul(base, _EYE3 + np.sin(angle) * kk_k + (1.0 - np.cos(angle)) * kk_kk)
        omega[k] = wp + u[k] * qd[:, k, None]
        alpha[k] = ap + u[k] * qdd[:, k, None] + _cross_rows(wp, u[k]) * qd[:, k, None]
        rc = np.matmul(rot[k], chain.com[k])
        com[k] = origin[k] + rc
        acc_c[k] = (
            acc_o[k] + _cross_rows(alpha[k], rc) + _cross_rows(omega[k], _cross_rows(omega[k], rc))
        )
    # Per-state blocks of M, Q_a and J (connection_wrenches, constraint_jacobian).
    ik = np.matmul(np.matmul(rot, chain.inertia[:, None]), rot.transpose(0, 1, 3, 2))
    gyro = -_cross_rows(omega, np.matmul(ik, omega[..., None])[..., 0])  # (n, m, 3)
    mass0 = np.zeros((6 * n, 6 * n))
    qa0 = np.zeros(6 * n)
    jac0 = np.zeros((6 * n, 6 * n))
    for k in range(n):
        mass0[6 * k : 6 * k + 3, 6 * k : 6 * k + 3] = chain.mass[k] * _EYE3
        qa0[6 * k : 6 * k + 3] = chain.mass[k] * chain.gravity
        jac0[6 * k : 6 * k + 3, 6 * k : 6 * k + 3] = _EYE3
        jac0[6 * k + 3 : 6 * k + 6, 6 * k + 3 : 6 * k + 6] = _EYE3
        p = chain.parent[k]
        if p >= 0:
            jac0[6 * k : 6 * k + 3, 6 * p : 6 * p + 3] = _NEG_EYE3
            jac0[6 * k + 3 : 6 * k + 6, 6 * p + 3 : 6 * p + 6] = _NEG_EYE3
    own = np.stack([-_skew_rows(origin[k] - com[k]) for k in range(n)], axis=1)  # (m, n, 3, 3)
    kids = [k for k in range(n) if chain.parent[k] >= 0]
    par = np.stack([_skew_rows(origin[k] - com[chain.parent[k]]) for k in kids] or
                   [np.zeros((m, 0, 3))], axis=1)  # fmt: skip
    # Flat indices of the per-state entries, in the (body, row, column) order of the values.
    a3 = np.arange(3)
    blk = lambda r0, c0: ((r0[:, None, None] + a3[:, None]) * 6 * n  # noqa: E731
                          + c0[:, None, None] + a3).ravel()  # fmt: skip
    body = 6 * np.arange(n)
    at_mass = blk(body + 3, body + 3)
    at_own = blk(body, body + 3)
    at_par = blk(6 * np.array(kids, dtype=int), 6 * chain.parent[kids] + 3)
    at_rot = (body[:, None] + 3 + a3).ravel()
    at_lin = (body[:, None] + a3).ravel()
    ik_s, gyro_s = ik.transpose(1, 0, 2, 3), gyro.transpose(1, 0, 2)
    acc_s, alpha_s = acc_c.transpose(1, 0, 2), alpha.transpose(1, 0, 2)
    force, moment = np.zeros((m, n, 3)), np.zeros((m, n, 3))
    for i in range(m):
        mass_matrix, qa, jac = mass0.copy(), qa0.copy(), jac0.copy()
        qacc = np.zeros(6 * n)
        mass_matrix.flat[at_mass] = ik_s[i].ravel()
        qa[at_rot] = gyro_s[i].ravel()
        qacc[at_lin] = acc_s[i].ravel()
        qacc[at_rot] = alpha_s[i].ravel()
        jac.flat[at_own] = own[i].ravel()
        jac.flat[at_par] = par[i].ravel()
        lam = np.linalg.solve(jac @ jac.T, jac @ (qa - mass_matrix @ qacc)).reshape(n, 6)
        force[i], moment[i] = -lam[:, :3], -lam[:, 3:]
    return force, moment


def com_accelerations(chain: Chain, q: np.ndarray, qd: np.ndarray, qdd: np.ndarray) -> np.ndarray:
    """(n, 3) COM accelerations of the bodies (the kinematics alone)."""
    return kinematics(chain, q, qd, qdd).acc_com
