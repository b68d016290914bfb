"""Independent 3-D mechanics checks of biosim.core.inverse and biosim.core.contact.

Every reference below is derived in this file (Newton-Euler by hand, forward kinematics and
their analytic derivatives, a Lagrangian differentiated symbolically with sympy or numerically,
statics of a body on two supports, the damped-spring bounce of a ball). Nothing is read back
from the function under test; MuJoCo's own data (``xmat``, ``subtree_com``, contact points)
is used only for the state, never as a reference value.

Conventions used throughout (MuJoCo, documented in its "qpos/qvel" section):

* a ball joint's qpos is the unit quaternion (w, x, y, z) of the child relative to the parent
  and its qvel is the angular velocity **in the child body's frame**; its qacc is the time
  derivative of that local vector. With R the body-to-world rotation, the world angular
  velocity is omega = R w_l and the world angular acceleration is
  alpha = d/dt (R w_l) = R [w_l]x w_l + R dw_l/dt = R dw_l/dt (w_l x w_l = 0);
* a free joint's qvel is (linear velocity of the body origin in the world frame, angular
  velocity in the body frame); its qacc likewise (the first three are the classical
  acceleration of the body origin).
"""

from __future__ import annotations

import math

import mujoco
import numpy as np
import pytest
from scipy.spatial.transform import Rotation

from biosim.core import contact, inverse

G = 9.81
GRAV = np.array([0.0, 0.0, -G])


def _quat_to_matrix(q_wxyz: np.ndarray) -> np.ndarray:
    """Body-to-world rotation of a MuJoCo (w, x, y, z) quaternion, via scipy (x, y, z, w)."""
    w, x, y, z = q_wxyz
    return Rotation.from_quat([x, y, z, w]).as_matrix()


def _newton_euler_about(point, com, mass, inertia_w, omega, alpha, a_com):
    """Wrench (force, moment about ``point``) that must act on a rigid body besides gravity.

    Newton: F + m g = m a_com, so F = m (a_com - g). Euler about the COM:
    M_com = I_w alpha + omega x (I_w omega), where M_com is the moment about the COM of
    everything but gravity (gravity acts at the COM). The same wrench about ``point`` is
    M_point = M_com + (com - point) x F.
    """
    force = mass * (a_com - GRAV)
    m_com = inertia_w @ alpha + np.cross(omega, inertia_w @ omega)
    return force, m_com + np.cross(com - point, force)


# --------------------------------------------------------------------------------------------
# 1(a) spherical pendulum: one body on a ball joint, general 3-D state
# --------------------------------------------------------------------------------------------

BALL_M = 2.3  # kg
BALL_I = np.array([0.07, 0.11, 0.15])  # kg m^2, principal, about the COM, body axes
BALL_COM = np.array([0.07, -0.04, -0.31])  # m, COM in the body frame (off every axis)
BALL_BODY_POS = np.array([0.1, -0.2, 1.5])  # m, body origin at qpos = identity, world


def _ball_xml(jpos) -> str:
    """The pendulum; ``jpos`` puts the ball joint's anchor off the body origin (body frame)."""
    p, c, i = BALL_BODY_POS, BALL_COM, BALL_I
    return f"""
    <mujoco>
      <option gravity="0 0 -{G}"/>
      <worldbody>
        <body name="bob" pos="{p[0]} {p[1]} {p[2]}">
          <joint name="ball" type="ball" pos="{jpos[0]} {jpos[1]} {jpos[2]}"/>
          <inertial pos="{c[0]} {c[1]} {c[2]}" mass="{BALL_M}"
                    diaginertia="{i[0]} {i[1]} {i[2]}"/>
        </body>
      </worldbody>
    </mujoco>
    """


@pytest.mark.parametrize("jpos", [(0.0, 0.0, 0.0), (0.02, 0.03, -0.05)])
@pytest.mark.parametrize(
    "quat,w_local,a_local",
    [
        ([0.8, 0.3, -0.4, 0.33], [1.3, -2.1, 0.7], [-3.0, 4.5, 2.2]),
        ([0.2, -0.7, 0.5, 0.45], [-2.4, 0.9, 3.1], [6.0, -1.5, -4.0]),
    ],
)
def test_ball_joint_reaction_wrench_newton_euler(jpos, quat, w_local, a_local) -> None:
    """Spherical pendulum: reaction = m (a_com - g); moment about the pivot by Newton-Euler."""
    model = mujoco.MjModel.from_xml_string(_ball_xml(jpos))
    data = mujoco.MjData(model)
    quat = np.array(quat) / np.linalg.norm(quat)
    w_local, a_local = np.array(w_local, float), np.array(a_local, float)
    inverse.set_motion(model, data, quat, w_local, a_local)
    world, body = inverse.joint_reactions(model, data)

    # The body turns about the anchor, which stays where it is at qpos = identity:
    # pivot = body pos + jpos (parent = world, no body quat).
    pivot = BALL_BODY_POS + np.array(jpos)
    R = _quat_to_matrix(quat)  # child body -> world
    omega, alpha = R @ w_local, R @ a_local  # see module docstring: local -> world
    r = R @ (BALL_COM - np.array(jpos))  # pivot -> COM, world
    # COM acceleration of a body rotating about a fixed pivot: alpha x r + omega x (omega x r).
    a_com = np.cross(alpha, r) + np.cross(omega, np.cross(omega, r))
    I_w = R @ np.diag(BALL_I) @ R.T  # inertia about the COM in world axes
    F, M = _newton_euler_about(pivot, pivot + r, BALL_M, I_w, omega, alpha, a_com)
    # Spelled out: M_pivot = I_w alpha + omega x I_w omega + r x m (a_com - g).
    np.testing.assert_allclose(
        M,
        I_w @ alpha + np.cross(omega, I_w @ omega) + np.cross(r, BALL_M * (a_com - GRAV)),
        atol=1e-12,
    )
    # The state is what the derivation assumes (the COM where the hand kinematics put it).
    np.testing.assert_allclose(data.xipos[1], pivot + r, atol=1e-12)

    np.testing.assert_allclose(world[0, :3], F, atol=1e-9)
    np.testing.assert_allclose(world[0, 3:], M, atol=1e-9)
    np.testing.assert_allclose(body[0, :3], R.T @ F, atol=1e-9)
    np.testing.assert_allclose(body[0, 3:], R.T @ M, atol=1e-9)
    # The ball joint's generalized force is that moment in the child frame (its dofs are the
    # body-frame angular velocity): MuJoCo's inverse dynamics agrees with the hand value.
    np.testing.assert_allclose(data.qfrc_inverse, R.T @ M, atol=1e-9)
    # The test has teeth: reading qvel/qacc as world vectors gives a different wrench.
    _, M_wrong = _newton_euler_about(
        pivot,
        pivot + r,
        BALL_M,
        I_w,
        w_local,
        a_local,
        np.cross(a_local, r) + np.cross(w_local, np.cross(w_local, r)),
    )
    assert np.abs(M_wrong - M).max() > 0.1


# --------------------------------------------------------------------------------------------
# 1(b) three-link chain of hinges about y, general state
# --------------------------------------------------------------------------------------------

# Per link: origin in the parent frame (= hinge anchor), COM in the link frame, mass,
# principal inertia about the COM. The last anchor and the last COM sit off the x-z
# plane (y != 0) so the reaction moments have x and z components, not only the hinge torque.
LINK_POS = [np.array([0.05, 0.0, 2.0]), np.array([0.02, 0.0, -0.45]), np.array([0.0, 0.03, -0.4])]
LINK_COM = [
    np.array([0.03, 0.0, -0.22]),
    np.array([-0.02, 0.0, -0.18]),
    np.array([0.04, 0.06, -0.1]),
]
LINK_M = [3.0, 2.0, 1.0]
LINK_I = [
    np.array([0.05, 0.04, 0.03]),
    np.array([0.03, 0.025, 0.02]),
    np.array([0.01, 0.008, 0.006]),
]


def _chain_xml() -> str:
    def body(k: int) -> str:
        p, c, i = LINK_POS[k], LINK_COM[k], LINK_I[k]
        inner = body(k + 1) if k + 1 < 3 else ""
        return (
            f'<body name="link{k}" pos="{p[0]} {p[1]} {p[2]}">'
            f'<joint name="j{k}" type="hinge" axis="0 1 0"/>'
            f'<inertial pos="{c[0]} {c[1]} {c[2]}" mass="{LINK_M[k]}" '
            f'diaginertia="{i[0]} {i[1]} {i[2]}"/>{inner}</body>'
        )

    motors = "".join(f'<motor name="m{k}" joint="j{k}"/>' for k in range(3))
    return (
        f'<mujoco><option gravity="0 0 -{G}"/><worldbody>{body(0)}</worldbody>'
        f"<actuator>{motors}</actuator></mujoco>"
    )


def _rot_y(phi: float) -> np.ndarray:
    c, s = math.cos(phi), math.sin(phi)
    return np.array([[c, 0.0, s], [0.0, 1.0, 0.0], [-s, 0.0, c]])


def _chain_kinematics(q, qd, qdd):
    """Hand forward kinematics with analytic velocities and accelerations.

    Link k turns by phi_k = q_0 + ... + q_k about the world y axis (all hinge axes stay along
    y), so omega_k = phi_k' y and alpha_k = phi_k'' y. A point x = p + R_k v fixed in link k
    has  x' = p' + omega_k x (R_k v)  and  x'' = p'' + alpha_k x (R_k v) + omega_k x (omega_k
    x R_k v). Returns per link: anchor, COM, rotation, omega, alpha, COM velocity, COM
    acceleration.
    """
    p, v_p, a_p = LINK_POS[0].copy(), np.zeros(3), np.zeros(3)
    phi = dphi = ddphi = 0.0
    R, omega, alpha = np.eye(3), np.zeros(3), np.zeros(3)  # of the previous link
    out = []
    for k in range(3):
        if k > 0:
            e = R @ LINK_POS[k]
            p = p + e
            v_p = v_p + np.cross(omega, e)
            a_p = a_p + np.cross(alpha, e) + np.cross(omega, np.cross(omega, e))
        phi, dphi, ddphi = phi + q[k], dphi + qd[k], ddphi + qdd[k]
        R = _rot_y(phi)
        omega, alpha = np.array([0.0, dphi, 0.0]), np.array([0.0, ddphi, 0.0])
        d = R @ LINK_COM[k]
        c = p + d
        v_c = v_p + np.cross(omega, d)
        a_c = a_p + np.cross(alpha, d) + np.cross(omega, np.cross(omega, d))
        out.append((p.copy(), c, R, omega, alpha, v_c, a_c))
    return out


def _chain_coms(q) -> np.ndarray:
    return np.array([s[1] for s in _chain_kinematics(q, np.zeros(3), np.zeros(3))])


CHAIN_STATES = [
    ([0.4, -0.7, 1.1], [1.5, -2.0, 0.8], [3.0, -1.2, 4.5]),
    ([-1.2, 0.9, -0.5], [-0.6, 2.7, -1.9], [-2.2, 5.0, 1.3]),
]


@pytest.mark.parametrize("q,qd,qdd", CHAIN_STATES)
def test_three_link_chain_reactions_by_hand(q, qd, qdd) -> None:
    """Joint j carries the links below it: F_j = sum m_k (a_k - g), moment by Newton-Euler."""
    q, qd, qdd = (np.array(x, float) for x in (q, qd, qdd))
    kin = _chain_kinematics(q, qd, qdd)

    # Self-check of the hand kinematics: finite differences of the position function along
    # q(t) = q + qd t + qdd t^2 / 2 (truncation O(h^2) ~ 1e-8, round-off eps/h^2 ~ 1e-8).
    h = 1e-4
    path = [_chain_coms(q + qd * t + 0.5 * qdd * t * t) for t in (-h, 0.0, h)]
    np.testing.assert_allclose((path[2] - path[0]) / (2 * h), [s[5] for s in kin], atol=1e-6)
    np.testing.assert_allclose(
        (path[2] - 2 * path[1] + path[0]) / h**2, [s[6] for s in kin], atol=1e-5
    )

    model = mujoco.MjModel.from_xml_string(_chain_xml())
    data = mujoco.MjData(model)
    inverse.set_motion(model, data, q, qd, qdd)
    world, body = inverse.joint_reactions(model, data)
    for j in range(3):
        anchor, R_j = kin[j][0], kin[j][2]
        F = np.zeros(3)
        M = np.zeros(3)
        for k in range(j, 3):  # the subtree below joint j
            _, c, R, omega, alpha, _, a_c = kin[k]
            I_w = R @ np.diag(LINK_I[k]) @ R.T
            f_k, m_k = _newton_euler_about(anchor, c, LINK_M[k], I_w, omega, alpha, a_c)
            F, M = F + f_k, M + m_k
        np.testing.assert_allclose(world[j, :3], F, atol=1e-9)
        np.testing.assert_allclose(world[j, 3:], M, atol=1e-9)
        np.testing.assert_allclose(body[j, :3], R_j.T @ F, atol=1e-9)
        np.testing.assert_allclose(body[j, 3:], R_j.T @ M, atol=1e-9)
    # The off-plane COM makes the moments genuinely 3-D (x and z parts), so the check above
    # covers the full lever-arm transport, not only the hinge torque.
    assert np.abs(world[:, [3, 5]]).max() > 0.1


def _lagrangian_torques_sympy(q, qd, qdd) -> np.ndarray:
    """tau = d/dt dL/dqd - dL/dq, with L = T - V built and differentiated symbolically."""
    sp = pytest.importorskip("sympy")
    qs = sp.symbols("q0:3")
    qds = sp.symbols("qd0:3")
    qdds = sp.symbols("qdd0:3")

    def rot(phi):
        return sp.Matrix([[sp.cos(phi), 0, sp.sin(phi)], [0, 1, 0], [-sp.sin(phi), 0, sp.cos(phi)]])

    T = sp.Integer(0)
    V = sp.Integer(0)
    p = sp.Matrix(LINK_POS[0].tolist())
    phi = sp.Integer(0)
    phid = sp.Integer(0)
    R = None
    for k in range(3):
        if k > 0:
            p = p + R * sp.Matrix(LINK_POS[k].tolist())
        phi, phid = phi + qs[k], phid + qds[k]
        R = rot(phi)
        c = p + R * sp.Matrix(LINK_COM[k].tolist())
        c_dot = c.jacobian(qs) * sp.Matrix(qds)
        # Rotational energy: omega = phi' y in world, omega^T (R I R^T) omega = I_yy phi'^2.
        T += (
            sp.Rational(1, 2) * LINK_M[k] * (c_dot.T * c_dot)[0]
            + sp.Rational(1, 2) * LINK_I[k][1] * phid**2
        )
        V += LINK_M[k] * G * c[2]
    L = T - V
    tau = []
    for i in range(3):
        dl_dqd = sp.diff(L, qds[i])
        # d/dt (dL/dqd_i) by the chain rule over q and qd.
        ddt = sum(
            sp.diff(dl_dqd, qs[j]) * qds[j] + sp.diff(dl_dqd, qds[j]) * qdds[j] for j in range(3)
        )
        tau.append(ddt - sp.diff(L, qs[i]))
    f = sp.lambdify((qs, qds, qdds), tau, "numpy")
    return np.array(f(q, qd, qdd), dtype=float)


def _lagrangian_numeric(q, qd) -> float:
    kin = _chain_kinematics(q, qd, np.zeros(3))
    T = sum(
        0.5 * LINK_M[k] * kin[k][5] @ kin[k][5] + 0.5 * LINK_I[k][1] * kin[k][3][1] ** 2
        for k in range(3)
    )
    V = sum(LINK_M[k] * G * kin[k][1][2] for k in range(3))
    return T - V


def _lagrangian_torques_numeric(q, qd, qdd) -> np.ndarray:
    """The same Euler-Lagrange equations by finite differences of a numeric L(q, qd).

    L is quadratic in qd, so dL/dqd_i by central differences with a unit step is exact up to
    round-off. d/dt of it along (qd, qdd) and dL/dq use central differences with h = 1e-5:
    truncation ~ h^2 and round-off ~ eps |L| / h, both ~ 1e-9 here.
    """
    eye = np.eye(3)

    def dl_dqd(qq, vv, i):
        return 0.5 * (_lagrangian_numeric(qq, vv + eye[i]) - _lagrangian_numeric(qq, vv - eye[i]))

    h = 1e-5
    tau = np.zeros(3)
    for i in range(3):
        ddt = (dl_dqd(q + h * qd, qd + h * qdd, i) - dl_dqd(q - h * qd, qd - h * qdd, i)) / (2 * h)
        dl_dq = (
            _lagrangian_numeric(q + h * eye[i], qd) - _lagrangian_numeric(q - h * eye[i], qd)
        ) / (2 * h)
        tau[i] = ddt - dl_dq
    return tau


@pytest.mark.parametrize("method,tol", [("sympy", 1e-9), ("numeric", 1e-6)])
@pytest.mark.parametrize("q,qd,qdd", CHAIN_STATES)
def test_three_link_chain_torques_match_lagrangian(method, tol, q, qd, qdd) -> None:
    """M(q) qdd + C(q, qd) qd + G(q) from the Lagrangian = hinge torques biosim reports."""
    q, qd, qdd = (np.array(x, float) for x in (q, qd, qdd))
    if method == "sympy":
        tau = _lagrangian_torques_sympy(q, qd, qdd)
    else:
        tau = _lagrangian_torques_numeric(q, qd, qdd)
    model = mujoco.MjModel.from_xml_string(_chain_xml())
    data = mujoco.MjData(model)
    inverse.set_motion(model, data, q, qd, qdd)
    world, body = inverse.joint_reactions(model, data)
    # Every hinge axis is world y; the reaction moment's axis component is the joint torque.
    np.testing.assert_allclose(world[:, 4], tau, atol=tol)
    np.testing.assert_allclose(body[:, 4], tau, atol=tol)  # R_y keeps the y axis
    u, residual = inverse.actuator_solution(model, data)
    np.testing.assert_allclose(u, tau, atol=tol)
    np.testing.assert_allclose(residual, 0.0, atol=1e-9)


# --------------------------------------------------------------------------------------------
# 1(c) free-floating body, prescribed motion, no contacts
# --------------------------------------------------------------------------------------------

FREE_M = 4.2
FREE_I = np.array([0.09, 0.13, 0.17])
FREE_COM = np.array([0.05, -0.03, 0.08])  # COM in the body frame, off the origin

FREE_XML = f"""
<mujoco>
  <option gravity="0 0 -{G}"/>
  <worldbody>
    <body name="floater" pos="0 0 1">
      <freejoint name="root"/>
      <inertial pos="{FREE_COM[0]} {FREE_COM[1]} {FREE_COM[2]}" mass="{FREE_M}"
                diaginertia="{FREE_I[0]} {FREE_I[1]} {FREE_I[2]}"/>
    </body>
  </worldbody>
</mujoco>
"""


def _free_state():
    quat = np.array([0.6, -0.2, 0.7, 0.35])
    quat /= np.linalg.norm(quat)
    pos = np.array([0.3, -0.4, 1.2])
    v0, w_l = np.array([0.5, -1.1, 0.3]), np.array([1.7, -0.8, 2.3])
    return pos, quat, v0, w_l


def test_free_body_residual_is_the_net_wrench() -> None:
    """No contact, no actuator: the root's residual wrench = m (a_com - g), Newton-Euler."""
    model = mujoco.MjModel.from_xml_string(FREE_XML)
    data = mujoco.MjData(model)
    pos, quat, v0, w_l = _free_state()
    a0, al_l = np.array([1.2, 0.4, -2.5]), np.array([-3.1, 2.2, 0.9])
    inverse.set_motion(model, data, np.r_[pos, quat], np.r_[v0, w_l], np.r_[a0, al_l])
    R = _quat_to_matrix(quat)
    omega, alpha, r = R @ w_l, R @ al_l, R @ FREE_COM
    a_com = a0 + np.cross(alpha, r) + np.cross(omega, np.cross(omega, r))  # origin -> COM
    I_w = R @ np.diag(FREE_I) @ R.T
    F, M = _newton_euler_about(pos, pos + r, FREE_M, I_w, omega, alpha, a_com)

    _, residual = inverse.actuator_solution(model, data)
    # Free-joint generalized forces: world force on the origin's translation, then the moment
    # about the body origin in the body frame (the rotational dofs are body-frame).
    np.testing.assert_allclose(residual[:3], F, atol=1e-9)
    np.testing.assert_allclose(residual[3:], R.T @ M, atol=1e-9)
    world, body = inverse.joint_reactions(model, data)
    np.testing.assert_allclose(world[0, :3], F, atol=1e-9)
    np.testing.assert_allclose(world[0, 3:], M, atol=1e-9)  # about the body origin
    np.testing.assert_allclose(body[0], np.r_[R.T @ F, R.T @ M], atol=1e-9)


def test_free_body_torque_free_flight_needs_no_residual() -> None:
    """Ballistic COM and Euler's torque-free equations: nothing needs to act on the body."""
    model = mujoco.MjModel.from_xml_string(FREE_XML)
    data = mujoco.MjData(model)
    pos, quat, v0, w_l = _free_state()
    # Body frame = principal frame: I dw/dt + w x (I w) = 0  (Euler, no torque).
    al_l = -np.cross(w_l, FREE_I * w_l) / FREE_I
    R = _quat_to_matrix(quat)
    omega, alpha, r = R @ w_l, R @ al_l, R @ FREE_COM
    # The COM falls freely: a_com = g, so the origin accelerates by g - alpha x r - w x (w x r).
    a0 = GRAV - np.cross(alpha, r) - np.cross(omega, np.cross(omega, r))
    inverse.set_motion(model, data, np.r_[pos, quat], np.r_[v0, w_l], np.r_[a0, al_l])
    _, residual = inverse.actuator_solution(model, data)
    np.testing.assert_allclose(residual, 0.0, atol=1e-9)
    world, _ = inverse.joint_reactions(model, data)
    np.testing.assert_allclose(world[0], 0.0, atol=1e-9)


# --------------------------------------------------------------------------------------------
# 2. one rigid body on two box feet: per-foot COP, load split, ZMP
# --------------------------------------------------------------------------------------------

FOOT = (0.12, 0.04, 0.02)  # foot box half sizes (m): long in x, narrow in y
Y_L, Y_R = 0.14, -0.10  # foot centres (body frame y)
PELVIS = (0.15, 0.12, 0.08)
PELVIS_POS = np.array([0.03, 0.05, 0.6])  # pelvis box centre in the body frame
M_PELVIS, M_FOOT = 30.0, 2.0
MU = 1.5

BIPED_XML = f"""
<mujoco>
  <option gravity="0 0 -{G}" timestep="0.001"/>
  <worldbody>
    <geom name="floor" type="plane" size="5 5 0.1" friction="{MU} 0.005 0.0001"/>
    <body name="pelvis" pos="0 0 {FOOT[2]}">
      <freejoint name="root"/>
      <geom name="pelvis" type="box" size="{PELVIS[0]} {PELVIS[1]} {PELVIS[2]}"
            pos="{PELVIS_POS[0]} {PELVIS_POS[1]} {PELVIS_POS[2]}" mass="{M_PELVIS}"
            contype="0" conaffinity="0"/>
      <geom name="foot_l" type="box" size="{FOOT[0]} {FOOT[1]} {FOOT[2]}" pos="0 {Y_L} 0"
            mass="{M_FOOT}"/>
      <geom name="foot_r" type="box" size="{FOOT[0]} {FOOT[1]} {FOOT[2]}" pos="0 {Y_R} 0"
            mass="{M_FOOT}"/>
    </body>
  </worldbody>
</mujoco>
"""

FEET = contact.ContactGroups(groups={"foot_l": ("foot_l",), "foot_r": ("foot_r",)})
MASS = M_PELVIS + 2 * M_FOOT
WEIGHT = MASS * G
# COM in the body frame, by hand from the three geoms' masses and centres.
COM_BODY = (
    M_PELVIS * PELVIS_POS + M_FOOT * np.array([0, Y_L, 0]) + M_FOOT * np.array([0, Y_R, 0])
) / MASS


def _stand(push_xy) -> tuple[mujoco.MjModel, mujoco.MjData]:
    model = mujoco.MjModel.from_xml_string(BIPED_XML)
    data = mujoco.MjData(model)
    body = model.body("pelvis").id
    mujoco.mj_forward(model, data)
    for _ in range(3000):  # 3 s: the soft contacts settle to ~1e-7 of the weight
        data.xfrc_applied[body, :2] = push_xy  # at the body's COM (MuJoCo's convention)
        mujoco.mj_step(model, data)
    mujoco.mj_forward(model, data)
    return model, data


# Pushes (N) well inside friction (|F| / W < 0.05 << mu) and tipping (ZMP shift h F / W
# < 3 cm, the ZMP stays > 4 cm inside the support area).
@pytest.mark.parametrize("push", [(0.0, 0.0), (12.0, 0.0), (0.0, 15.0), (-8.0, -12.0)])
def test_two_feet_cop_load_split_and_zmp(push) -> None:
    model, data = _stand(push)
    reader = contact.ContactReader(model, FEET)
    body = model.body("pelvis").id
    R, origin = data.xmat[body].reshape(3, 3), data.xpos[body]
    com = origin + R @ COM_BODY
    np.testing.assert_allclose(com, data.subtree_com[body], atol=1e-12)  # hand COM is right
    Fx, Fy = push
    h = com[2]  # COM height above the ground plane z = 0

    wrench = reader.wrenches(data)
    total = wrench.sum(axis=0)
    N_l, N_r = reader.normal_forces(data)
    cop_l, cop_r = reader.cops(data)
    zmp = reader.zmp(data)
    # Settling residual: the body is at rest (or creeps at constant speed under the push:
    # MuJoCo's soft friction), so accelerations are ~0 and statics hold to ~1e-7 W.
    assert np.abs(data.qacc).max() < 1e-5

    # Statics of the whole body: ground force = -(weight + push); no moment about the COM.
    np.testing.assert_allclose(total[:3], [-Fx, -Fy, WEIGHT], atol=1e-6 * WEIGHT)
    np.testing.assert_allclose(total[3:], np.cross(com, total[:3]), atol=1e-6 * WEIGHT)
    assert N_l + N_r == pytest.approx(WEIGHT, abs=1e-6 * WEIGHT)

    # Each foot's COP inside its own footprint (checked in the body frame).
    for cop, yc in ((cop_l, Y_L), (cop_r, Y_R)):
        local = R.T @ (cop - origin)
        assert abs(local[0]) <= FOOT[0] + 1e-9
        assert abs(local[1] - yc) <= FOOT[1] + 1e-9

    # Static ZMP on the ground plane z = 0 (moment about the COM of the ground force at the
    # ZMP vanishes): x_zmp = x_com + h F_x / W, y_zmp = y_com + h F_y / W.
    zmp_static = np.array([com[0] + h * Fx / WEIGHT, com[1] + h * Fy / WEIGHT])
    plane_cop = contact.cop_from_wrench(total, np.zeros(3), [0, 0, 1])
    np.testing.assert_allclose(plane_cop[:2], zmp_static, atol=1e-6)
    # The reader's ZMP is the normal-force mean of the contact points, which MuJoCo puts
    # midway into the penetration (z_i ~ -1e-4 m). Friction f_t at depth z_i moves the
    # moment-free point by z_i f_t / N, so the two agree exactly at rest and to within
    # max|z_i| |F_t| / W under a push (factor 2: the corners' friction is not quite parallel).
    depth = np.abs(data.contact.pos[: data.ncon, 2]).max()
    tol = 2 * depth * math.hypot(Fx, Fy) / WEIGHT + 1e-9
    np.testing.assert_allclose(zmp[:2], plane_cop[:2], atol=tol)
    np.testing.assert_allclose(zmp[:2], zmp_static, atol=tol + 1e-6)

    # Beam on two supports, exact: the supports are the feet's COPs, so
    # N_l + N_r = W and N_l y_l + N_r y_r = W y_zmp  =>  N_l = W (y_zmp - y_r) / (y_l - y_r).
    # (Error: W * tol / (y_l - y_r) from the ZMP above.)
    y_zmp = zmp_static[1]
    beam_l = WEIGHT * (y_zmp - cop_r[1]) / (cop_l[1] - cop_r[1])
    assert N_l == pytest.approx(beam_l, abs=WEIGHT * (tol + 1e-6) / (Y_L - Y_R) + 1e-6)

    # Lever rule at the feet *centres* (the textbook beam): y_zmp from the COM and the push
    # moment F_y h. It is only a bound for finite feet: each foot's COP may sit anywhere in
    # its width, so |N_l - lever| <= W * half_width / (y_l - y_r) exactly (statics).
    c_l, c_r = (origin + R @ np.array([0.0, yc, 0.0]) for yc in (Y_L, Y_R))
    D, y_mid = c_l[1] - c_r[1], 0.5 * (c_l[1] + c_r[1])
    lever_l = WEIGHT * (y_zmp - c_r[1]) / D
    assert abs(N_l - lever_l) <= WEIGHT * FOOT[1] / D
    # Where inside that bound: a rigid body on equal corner springs (box-plane contacts are
    # the 4 corners, at y = y_c +- half_width) tilts so the loads are linear in y; the
    # moment W (y_zmp - y_mid) is shared between the feet couple and each foot's own corner
    # couple in the ratio (D/2)^2 : hw^2, so
    #   N_l = W/2 + W (y_zmp - y_mid) (D/2) / (2 ((D/2)^2 + hw^2)),
    # i.e. 10 % less load shift than the centre lever rule for these feet. MuJoCo's soft
    # contacts follow it to 1.1e-5 W at rest and to 2.2e-4 W under these pushes (the
    # pyramidal friction cone couples normal and friction rows, and each contact's
    # regularisation differs slightly), hence 1e-4 W and 1e-3 W.
    hw = FOOT[1]
    winkler_l = WEIGHT / 2 + WEIGHT * (y_zmp - y_mid) * (D / 2) / (2 * ((D / 2) ** 2 + hw**2))
    assert N_l == pytest.approx(winkler_l, abs=1e-3 * WEIGHT if any(push) else 1e-4 * WEIGHT)


def test_push_shifts_load_toward_the_foot_it_pushes_toward() -> None:
    """The extra moment F h of a lateral push moves load onto the foot on the push side."""
    _, rest = _stand((0.0, 0.0))
    model, pushed = _stand((0.0, 15.0))
    reader = contact.ContactReader(model, FEET)
    d_l = reader.normal_forces(pushed)[0] - reader.normal_forces(rest)[0]
    h = pushed.subtree_com[model.body("pelvis").id][2]
    D, hw = Y_L - Y_R, FOOT[1]
    # Centre-lever estimate F h / D; the corner-spring share (D/2)^2 / ((D/2)^2 + hw^2) of it
    # goes to the feet couple (see above), the rest to each foot's own COP shift.
    share = (D / 2) ** 2 / ((D / 2) ** 2 + hw**2)
    assert 0 < d_l < 15.0 * h / D
    assert d_l == pytest.approx(share * 15.0 * h / D, rel=0.01)  # 0.4 % measured


# --------------------------------------------------------------------------------------------
# 3. stance hysteresis over a bouncing ball
# --------------------------------------------------------------------------------------------

BALL_R = 0.05
DT = 5e-4


def _bounce(mass: float, solref: str, solimp: str, seconds: float, z0: float = 0.8):
    xml = f"""
    <mujoco>
      <option gravity="0 0 -{G}" timestep="{DT}"/>
      <worldbody>
        <geom name="floor" type="plane" size="5 5 0.1"/>
        <body name="ball" pos="0 0 {z0}">
          <freejoint/>
          <geom name="ball" type="sphere" size="{BALL_R}" mass="{mass}" solref="{solref}"
                solimp="{solimp}"/>
        </body>
      </worldbody>
    </mujoco>"""
    model = mujoco.MjModel.from_xml_string(xml)
    data = mujoco.MjData(model)
    reader = contact.ContactReader(model, contact.ContactGroups(groups={"ball": ("ball",)}))
    n = int(round(seconds / DT))
    t, z, fn = np.zeros(n), np.zeros(n), np.zeros(n)
    for i in range(n):
        mujoco.mj_forward(model, data)  # contacts and forces of exactly this state
        t[i], z[i], fn[i] = data.time, data.qpos[2], reader.normal_forces(data)[0]
        mujoco.mj_step(model, data)
    return t, z, fn


def _contact_phases(z: np.ndarray) -> list[tuple[int, int]]:
    """[start, end) sample ranges where the sphere touches the plane geometrically (z < R)."""
    touching = np.r_[False, z < BALL_R, False].astype(int)
    edges = np.diff(touching)
    return list(zip(np.flatnonzero(edges == 1), np.flatnonzero(edges == -1), strict=True))


def _check_stance_against_bounces(t, z, fn):
    phases = _contact_phases(z)
    assert phases and phases[0][0] > 0  # starts in flight
    bounces = []  # (phase, time of the height minimum) for every phase followed by flight
    for a, b in phases:
        seg = z[a:b]
        inner = np.flatnonzero((seg[1:-1] < seg[:-2]) & (seg[1:-1] <= seg[2:])) + 1
        if b < len(z):  # lifted off again: one clean bounce, a single height minimum
            assert len(inner) == 1, f"phase at t={t[a]:.4f} has {len(inner)} minima"
            bounces.append((a, b, t[a + inner[0]]))
    stance = contact.stance_from_force(fn, contact.STANCE_ON_N, contact.STANCE_OFF_N)
    events = contact.stance_events(t, stance)
    ended = [e for e in events if not math.isnan(e["lift_off_s"])]
    assert len(ended) == len(bounces)  # one stance per bounce: no chatter, none missed
    resting = phases[-1][1] == len(z)
    assert len(events) == len(bounces) + int(resting)
    for (a, b, t_min), e in zip(bounces, ended, strict=True):
        # Touchdown within 2 samples of the geometric touchdown; the height minimum inside
        # the stance; lift-off no later than 2 samples after the geometric one. (A soft
        # contact's force can reach 0 while the sphere still overlaps the plane: the damper
        # would pull, MuJoCo clamps the normal force at 0 and the ball is already ballistic,
        # so the force-based lift-off may come earlier, with no force left after it.)
        assert t[a] - 1e-12 <= e["touchdown_s"] <= t[a] + 2 * DT + 1e-12
        assert e["touchdown_s"] < t_min < e["lift_off_s"] <= t[b] + 2 * DT + 1e-12
        i_lo = int(round(e["lift_off_s"] / DT))
        assert fn[i_lo:b].max(initial=0.0) < contact.STANCE_OFF_N
    return bounces, events, stance


def test_lively_ball_one_stance_per_bounce_and_restitution() -> None:
    """Stiff, lightly damped contact: k = 1e5 s^-2, b = 10 s^-1 (solref < 0, per unit mass)."""
    k, b, dmax = 1e5, 10.0, 0.99
    t, z, fn = _bounce(1.0, f"-{k} -{b}", f"{dmax} {dmax} 0.001", 3.0)
    bounces, events, _ = _check_stance_against_bounces(t, z, fn)
    assert len(bounces) == 4 and len(events) == 4 and z[-1] > BALL_R  # ends in flight
    # Restitution of a damped spring contact: the penetration r obeys r'' + d b r' + d k r ~ 0
    # (MuJoCo's impedance d = dmax blends the reference acceleration; its negative solref is
    # scaled k/dmax^2, b/dmax), so zeta = b / (2 sqrt(k / dmax)) and e = exp(-pi zeta / sqrt(1
    # - zeta^2)). Successive flight times scale by e (t_flight = 2 v / g).
    zeta = b / (2 * math.sqrt(k / dmax))
    e_pred = math.exp(-math.pi * zeta / math.sqrt(1 - zeta**2))

    def crossing(i):  # linear interpolation of the z = R crossing between samples i-1, i
        return t[i - 1] + DT * (z[i - 1] - BALL_R) / (z[i - 1] - z[i])

    phases = _contact_phases(z)
    flights = [crossing(phases[n + 1][0]) - crossing(phases[n][1]) for n in range(3)]
    ratios = np.array(flights[1:]) / np.array(flights[:-1])
    # Sampling of the crossings (DT / flight ~ 1e-3) and the force clamp at lift-off: 0.5 %.
    np.testing.assert_allclose(ratios, e_pred, rtol=5e-3)


def test_dead_ball_settles_into_one_stance_through_the_rest() -> None:
    """A 0.5 kg ball comes to rest with W = 4.9 N, between the off (1 N) and on (5 N) levels.

    The hysteresis keeps the resting ball in stance; a single 5 N threshold would call the
    resting ball airborne.
    """
    mass = 0.5
    assert contact.STANCE_OFF_N < mass * G < contact.STANCE_ON_N
    t, z, fn = _bounce(mass, "0.01 0.02", "0.9 0.95 0.001", 2.0)
    bounces, events, stance = _check_stance_against_bounces(t, z, fn)
    assert len(bounces) >= 2
    assert math.isnan(events[-1]["lift_off_s"]) and stance[-1]
    assert fn[-1] == pytest.approx(mass * G, rel=1e-6)  # at rest on the floor
    assert not (fn[-1] > contact.STANCE_ON_N)  # what a single on-threshold would see

    # Chatter: add sensor noise of peak-to-peak 3.8 N < on - off = 4 N. In flight the force
    # stays below 1.9 < on, at rest above 4.9 - 1.9 = 3.0 > off, so the hysteresis keeps
    # exactly the same stances (edges move by 2 samples at most), while either threshold
    # alone toggles on the noise many times.
    on, off = contact.STANCE_ON_N, contact.STANCE_OFF_N
    noisy = fn + np.random.default_rng(7).uniform(-1.9, 1.9, len(fn))
    noisy_events = contact.stance_events(t, contact.stance_from_force(noisy, on, off))
    assert len(noisy_events) == len(events)
    for clean, e in zip(events, noisy_events, strict=True):
        assert abs(e["touchdown_s"] - clean["touchdown_s"]) <= 2 * DT
        if not math.isnan(clean["lift_off_s"]):
            assert abs(e["lift_off_s"] - clean["lift_off_s"]) <= 2 * DT
    for threshold in (on, off):
        assert len(contact.stance_events(t, noisy > threshold)) > 10 * len(events)
