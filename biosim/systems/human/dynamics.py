"""Recursive Newton-Euler dynamics and the GRF estimator of [human34] Eqs. 3-4, in numpy.

Everything here reads only the model's geometry and mass properties from the
``MjModel`` (``body_parentid``, ``body_pos``/``body_quat``, ``jnt_type``/``jnt_axis``/
``jnt_pos``, ``qpos0``, ``body_mass``/``body_ipos``/``body_iquat``/``body_inertia``,
``opt.gravity``, and for the passive forces ``jnt_stiffness``/``qpos_spring``/
``dof_damping``/``dof_armature``). No MuJoCo dynamics function is called, so the tests can
compare it with ``mj_inverse`` as an independent check (README "Newton-Euler").

* :func:`kinematics` -- the outward pass: every body's rotation, COM, angular velocity and
  acceleration, and COM acceleration, from ``(q, qd, qdd)``. Hinges are applied in the
  body's order, each rotating about its anchor, exactly as MuJoCo composes them; the free
  joint's translational DOFs are world-aligned at the body origin and its rotational DOFs
  are body-frame angular velocities.
* :func:`rnea` -- the inward pass: each body's inertial wrench ``m (a - g)`` and
  ``I alpha + w x I w`` is summed over its subtree **about the world origin**, and each
  joint's generalized force is the projection of that subtree wrench moved to the joint
  (hinge: axis . moment about the anchor; free joint: the force and the body-frame moment
  about the body origin). All ``nv`` forces, the 6 root forces of the floating base
  included.
* :func:`grf_estimate` -- [human34] Eq. 3 (corrected sign) and Eq. 4 (with the missing
  ``r_i x m_i (a_i - g)`` terms): the total external force ``sum m_i (a_i - g)`` and its
  moment about the world origin ``sum [r_i x m_i (a_i - g) + I_i alpha_i + w_i x I_i w_i]``
  from the kinematics alone. Without other external forces it is the ground reaction.
"""

from __future__ import annotations

from dataclasses import dataclass

import mujoco
import numpy as np

_FREE = int(mujoco.mjtJoint.mjJNT_FREE)
_HINGE = int(mujoco.mjtJoint.mjJNT_HINGE)
_SLIDE = int(mujoco.mjtJoint.mjJNT_SLIDE)


def quat_to_mat(q: np.ndarray) -> np.ndarray:
    """Rotation matrix of a unit quaternion ``(w, x, y, z)`` (normalised first)."""
    w, x, y, z = np.asarray(q, dtype=float) / np.linalg.norm(q)
    return np.array([
        [1 - 2 * (y * y + z * z), 2 * (x * y - w * z), 2 * (x * z + w * y)],
        [2 * (x * y + w * z), 1 - 2 * (x * x + z * z), 2 * (y * z - w * x)],
        [2 * (x * z - w * y), 2 * (y * z + w * x), 1 - 2 * (x * x + y * y)],
    ])  # fmt: skip


def axis_angle(axis: np.ndarray, angle: float) -> np.ndarray:
    """Rotation matrix about the unit ``axis`` by ``angle`` (Rodrigues)."""
    u = np.asarray(axis, dtype=float)
    u = u / np.linalg.norm(u)
    k = np.array([[0, -u[2], u[1]], [u[2], 0, -u[0]], [-u[1], u[0], 0]])
    return np.eye(3) + np.sin(angle) * k + (1 - np.cos(angle)) * (k @ k)


@dataclass
class BodyState:
    """Per-body world quantities of :func:`kinematics` (arrays over ``nbody``; row 0 world).

    Attributes:
        rot: body-frame rotation (nbody, 3, 3).
        pos: body-frame origin (nbody, 3).
        com: COM position (nbody, 3).
        omega, alpha: angular velocity and acceleration (nbody, 3).
        acc_com: COM linear acceleration (nbody, 3).
        inertia: inertia about the COM in world axes (nbody, 3, 3).
        joint_anchor, joint_axis: world anchor and axis of every joint (njnt, 3); the free
            joint's anchor is the body origin.
    """

    rot: np.ndarray
    pos: np.ndarray
    com: np.ndarray
    omega: np.ndarray
    alpha: np.ndarray
    acc_com: np.ndarray
    inertia: np.ndarray
    joint_anchor: np.ndarray
    joint_axis: np.ndarray


def kinematics(model: mujoco.MjModel, q: np.ndarray, qd: np.ndarray, qdd: np.ndarray) -> BodyState:
    """Outward pass (module docstring). Supports free and hinge joints.

    Raises:
        NotImplementedError: a ball or slide joint.
    """
    nb = model.nbody
    rot = np.zeros((nb, 3, 3))
    rot[0] = np.eye(3)
    pos = np.zeros((nb, 3))
    omega = np.zeros((nb, 3))
    alpha = np.zeros((nb, 3))
    # velocity and acceleration of the body-frame origin
    vel = np.zeros((nb, 3))
    acc = np.zeros((nb, 3))
    com = np.zeros((nb, 3))
    acc_com = np.zeros((nb, 3))
    inertia = np.zeros((nb, 3, 3))
    anchor = np.zeros((model.njnt, 3))
    axes = np.zeros((model.njnt, 3))
    for b in range(1, nb):
        p = int(model.body_parentid[b])
        r_p, o_p, w, al, v, a = rot[p], pos[p], omega[p], alpha[p], vel[p], acc[p]
        # the body frame fixed to the parent (before its joints)
        o = o_p + r_p @ model.body_pos[b]
        r = r_p @ quat_to_mat(model.body_quat[b])
        d = o - o_p
        v = v + np.cross(w, d)
        a = a + np.cross(al, d) + np.cross(w, np.cross(w, d))
        for j in range(model.body_jntadr[b], model.body_jntadr[b] + model.body_jntnum[b]):
            jt, qa, va = int(model.jnt_type[j]), model.jnt_qposadr[j], model.jnt_dofadr[j]
            if jt == _FREE:
                o = np.array(q[qa : qa + 3], dtype=float)
                r = quat_to_mat(q[qa + 3 : qa + 7])
                v, a = np.array(qd[va : va + 3]), np.array(qdd[va : va + 3])
                w = r @ qd[va + 3 : va + 6]
                al = r @ qdd[va + 3 : va + 6]  # d(R w_local)/dt = R dw_local/dt
                anchor[j], axes[j] = o, np.nan
                continue
            if jt != _HINGE:
                raise NotImplementedError("rnea: only free and hinge joints are supported")
            u = r @ model.jnt_axis[j]
            pa = o + r @ model.jnt_pos[j]
            anchor[j], axes[j] = pa, u
            # velocity/acceleration of the anchor (a point of the current frame)
            dpa = pa - o
            v_a = v + np.cross(w, dpa)
            a_a = a + np.cross(al, dpa) + np.cross(w, np.cross(w, dpa))
            th, thd, thdd = q[qa] - model.qpos0[qa], qd[va], qdd[va]
            r_new = r @ axis_angle(model.jnt_axis[j], th)
            o_new = pa - r_new @ model.jnt_pos[j]
            al = al + u * thdd + np.cross(w, u * thd)
            w = w + u * thd
            v, a = v_a, a_a
            d = o_new - pa
            # transfer from the anchor to the new frame origin
            a = a + np.cross(al, d) + np.cross(w, np.cross(w, d))
            v = v + np.cross(w, d)
            r, o = r_new, o_new
        rot[b], pos[b], omega[b], alpha[b], vel[b], acc[b] = r, o, w, al, v, a
        c = o + r @ model.body_ipos[b]
        dc = c - o
        com[b] = c
        acc_com[b] = a + np.cross(al, dc) + np.cross(w, np.cross(w, dc))
        ri = r @ quat_to_mat(model.body_iquat[b])
        inertia[b] = ri @ np.diag(model.body_inertia[b]) @ ri.T
    return BodyState(rot, pos, com, omega, alpha, acc_com, inertia, anchor, axes)


def body_wrenches(model: mujoco.MjModel, ks: BodyState) -> tuple[np.ndarray, np.ndarray]:
    """Each body's inertial force ``m (a - g)`` and its moment about the world origin
    ``c x m (a - g) + I alpha + w x I w``, ``(nbody, 3)`` each (row 0 zero)."""
    g = np.asarray(model.opt.gravity, dtype=float)
    m = model.body_mass[:, None]
    f = m * (ks.acc_com - g)
    iw = np.einsum("bij,bj->bi", ks.inertia, ks.omega)
    n = np.cross(ks.com, f) + np.einsum("bij,bj->bi", ks.inertia, ks.alpha) + np.cross(ks.omega, iw)
    f[0] = 0.0
    n[0] = 0.0
    return f, n


def passive_forces(model: mujoco.MjModel, q: np.ndarray, qd: np.ndarray) -> np.ndarray:
    """Joint springs and dampers (MuJoCo's ``qfrc_passive`` for hinge/slide joints):
    ``-k (q - q_spring) - b qd``; the free joint gets only its damping."""
    out = -model.dof_damping * np.asarray(qd, dtype=float)
    for j in range(model.njnt):
        jt = int(model.jnt_type[j])
        if jt in (_HINGE, _SLIDE) and model.jnt_stiffness[j] != 0.0:
            qa, va = model.jnt_qposadr[j], model.jnt_dofadr[j]
            out[va] -= model.jnt_stiffness[j] * (q[qa] - model.qpos_spring[qa])
    return out


def rnea(
    model: mujoco.MjModel,
    q: np.ndarray,
    qd: np.ndarray,
    qdd: np.ndarray,
    passive: bool = True,
) -> np.ndarray:
    """Generalized forces (nv,) that produce ``qdd`` at ``(q, qd)`` with no contacts or other
    constraints: the Newton-Euler inverse dynamics, armature included, minus the passive
    joint forces when ``passive`` (MuJoCo's ``qfrc_inverse`` with constraints disabled)."""
    ks = kinematics(model, q, qd, qdd)
    f, n = body_wrenches(model, ks)
    for b in range(model.nbody - 1, 0, -1):  # children have larger ids than their parent
        p = int(model.body_parentid[b])
        if p > 0:
            f[p] += f[b]
            n[p] += n[b]
    tau = np.zeros(model.nv)
    for j in range(model.njnt):
        b, jt, va = int(model.jnt_bodyid[j]), int(model.jnt_type[j]), model.jnt_dofadr[j]
        pa = ks.joint_anchor[j]
        n_a = n[b] - np.cross(pa, f[b])  # subtree moment about the joint anchor
        if jt == _FREE:
            tau[va : va + 3] = f[b]
            tau[va + 3 : va + 6] = ks.rot[b].T @ n_a
        else:
            tau[va] = ks.joint_axis[j] @ n_a
    tau += model.dof_armature * np.asarray(qdd, dtype=float)
    if passive:
        tau -= passive_forces(model, q, qd)
    return tau


def grf_estimate(
    model: mujoco.MjModel, q: np.ndarray, qd: np.ndarray, qdd: np.ndarray
) -> np.ndarray:
    """[human34] Eqs. 3-4 (corrected): the external wrench ``(6,)`` on the whole body,
    force ``sum m_i (a_i - g)`` (N) and moment about the world origin (N m), from the
    kinematics and the segments' mass properties only."""
    f, n = body_wrenches(model, kinematics(model, q, qd, qdd))
    return np.concatenate([f.sum(axis=0), n.sum(axis=0)])
