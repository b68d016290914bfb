"""Controllers of the human model, with their config dataclasses.

* ``lqr_stand`` (forward simulation, the default): quiet standing under the orthosis. The
  AFO springs (2 x 115 N m/rad at the ankles) are far weaker than the gravitational toppling
  stiffness m g h (about 618 N x 0.95 m = 590 N m/rad), so the ankles alone cannot hold the
  body up: balance comes from the hips and trunk (a hip strategy). One discrete LQR on the
  linearised whole-body dynamics with the feet in contact (MuJoCo finite differences around
  the upright equilibrium, computed at reset) gives the torques of the 8 orthosis motors
  and the 20 upper-body servos (the user's voluntary trunk, neck and arms); every torque is
  clipped to its actuator's limit (README "Standing").
* ``gait_playback`` (prescribed motion, :mod:`biosim.core.inverse`): both legs follow the
  [perry] normal-gait hip/knee/ankle angles (``data/normal_gait_perry.csv``) through a
  periodic spline, the left leg half a cycle after the right, the arms the table's
  shoulder/elbow columns; the pelvis moves forward at ``speed_m_s``, level, at its standing
  height. Inverse dynamics at every sample gives the orthosis moments, the AFO residual and
  the pelvis residual wrench.
"""

from __future__ import annotations

import copy
from importlib import resources

import mujoco
import numpy as np
import scipy.linalg

from biosim.common.gait import GaitTable, GaitTrajectory, other_leg
from biosim.core.inverse import JointTrajectoryMotion, actuator_solution
from biosim.core.schema import bounded, params_dataclass
from biosim.systems.human import names
from biosim.systems.human.params import HumanParams

#: Equilibrium-height search of ``lqr_stand``: offsets of the pelvis height (m) tried.
HEIGHT_SEARCH_M = (-0.006, 0.002, 801)
#: Finite-difference step of the linearisation.
FD_EPS = 1e-6


@params_dataclass
class LqrStandConfig:
    """LQR standing balance (module docstring). Costs are on normalised units: joint angle
    errors in rad, COM error in m, torques as fractions of their actuator's limit.

    Attributes:
        com_weight: cost on the horizontal whole-body COM offset from the centre of the feet.
        leg_joint_weight: cost on the 14 leg joint angles.
        upper_joint_weight: cost on the 20 trunk, neck and arm angles (posture holding).
        velocity_weight: cost on every generalised velocity.
        torque_weight: cost on every normalised torque.
        upper_torque_weight: extra factor on the upper-body servos' torque cost.
        knee_flexion_deg, elbow_flexion_deg: the reference standing posture (choice: 5 and
            10 deg, off the joints' 0-deg limits, so that no limit constraint is active at the
            operating point or enters the linearisation).
        settle_s: the reference moves from the initial pose to the equilibrium along a
            smoothstep over this time (zero offset when the run starts at the equilibrium),
            so a start away from it (the geometric zero pose) does not saturate the motors.
        push_impulse_n_s, push_start_s, push_duration_s: a forward (+x, world) horizontal
            force pulse on the pelvis COM, impulse / duration newtons from ``push_start_s``
            for ``push_duration_s``, written to ``qfrc_applied`` of the free joint's x
            translation (recorded every sample, so replays and metrics see it); 0: no push.
    """

    com_weight: bounded(0.0, 1e8) = 1e4
    leg_joint_weight: bounded(0.0, 1e6) = 10.0
    upper_joint_weight: bounded(0.0, 1e6) = 10.0
    velocity_weight: bounded(0.0, 1e6) = 0.1
    torque_weight: bounded(1e-6, 1e6) = 1.0
    upper_torque_weight: bounded(1e-3, 1e3) = 1.0
    knee_flexion_deg: bounded(0.0, 30.0) = 5.0
    elbow_flexion_deg: bounded(0.0, 60.0) = 10.0
    settle_s: bounded(0.0, 10.0) = 1.0
    push_impulse_n_s: bounded(-1e3, 1e3) = 0.0
    push_start_s: bounded(0.0, 1e4) = 1.0
    push_duration_s: bounded(1e-3, 10.0) = 0.1


def upright_qpos(
    model: mujoco.MjModel,
    pelvis_z: float,
    x: float = 0.0,
    knee_flexion_deg: float = 0.0,
    elbow_flexion_deg: float = 0.0,
) -> np.ndarray:
    """The zero pose with the pelvis COM at ``(x, 0, pelvis_z)``, level; optionally both
    knees and elbows flexed (standing posture off their 0-deg joint limits). A knee flexion
    k comes with hip flexion and ankle dorsiflexion k/2 each, so the pelvis stays level and
    the soles flat; the pelvis is lowered by the shortened leg."""
    q = model.qpos0.copy()
    k = np.radians(knee_flexion_deg) / 2.0
    drop = (1.0 - np.cos(k)) * sum(
        np.linalg.norm(model.body(names.body(b, "r")).pos) for b in ("shank", "foot")
    )
    q[0:3] = (x, 0.0, pelvis_z - drop)
    q[3:7] = (1.0, 0.0, 0.0, 0.0)
    for s in names.SIDES:
        k = np.radians(knee_flexion_deg)
        q[model.joint(names.sided("knee_angle", s)).qposadr[0]] = k
        q[model.joint(names.sided("hip_flexion", s)).qposadr[0]] = k / 2.0
        q[model.joint(names.sided("ankle_angle", s)).qposadr[0]] = k / 2.0
        q[model.joint(names.sided("elbow_flex", s)).qposadr[0]] = np.radians(elbow_flexion_deg)
    return q


def equilibrium_height(model: mujoco.MjModel, data: mujoco.MjData, q: np.ndarray) -> float:
    """Pelvis height at which the feet's soft contacts carry the body at rest (the vertical
    generalised force ``mj_inverse`` needs is smallest)."""
    lo, hi, n = HEIGHT_SEARCH_M
    z0 = q[2]
    best, best_z = np.inf, z0
    for dz in np.linspace(lo, hi, n):
        data.qpos[:] = q
        data.qpos[2] = z0 + dz
        data.qvel[:] = 0.0
        data.qacc[:] = 0.0
        mujoco.mj_inverse(model, data)
        f = abs(data.qfrc_inverse[2])
        if f < best:
            best, best_z = f, z0 + dz
    return best_z


#: Newton iterations of :func:`static_equilibrium` and its convergence threshold (N or N m).
EQ_ITERATIONS = 30
EQ_TOL = 1e-6


#: Finite-difference step of the equilibrium Newton's Jacobian (m or rad).
EQ_FD = 1e-7


def unactuated_dofs(model: mujoco.MjModel) -> np.ndarray:
    """The coordinates no actuator drives while standing: pelvis height, roll and pitch, and
    both ankles, subtalars and MTPs (the passive AFO)."""
    afo = [model.joint(j).dofadr[0] for s in names.SIDES for j in names.afo_joints(s)]
    return np.array([2, 3, 4, *afo])


def _unactuated_residual(model, data, q, dofs) -> np.ndarray:
    data.qpos[:] = q
    data.qvel[:] = 0.0
    data.qacc[:] = 0.0
    mujoco.mj_inverse(model, data)
    return data.qfrc_inverse[dofs].copy()


def equilibrium_newton(
    model: mujoco.MjModel,
    data: mujoco.MjData,
    q: np.ndarray,
    iterations: int = EQ_ITERATIONS,
    max_step: float | None = None,
) -> tuple[np.ndarray, float]:
    """Newton on :func:`unactuated_dofs` from ``q`` until ``mj_inverse`` at rest needs no
    force on them (to ``EQ_TOL``); ``max_step`` (m or rad) caps every step, so the feet never
    leave the floor while it converges from a posture far from equilibrium.

    Returns:
        ``(q, worst residual)`` (N or N m).
    """
    dofs = unactuated_dofs(model)
    q = q.copy()
    dq = np.zeros(model.nv)
    for _ in range(iterations):
        r = _unactuated_residual(model, data, q, dofs)
        if np.abs(r).max() < EQ_TOL:
            break
        jac = np.zeros((len(dofs), len(dofs)))
        for k, d in enumerate(dofs):
            dq[:] = 0.0
            dq[d] = EQ_FD
            qk = q.copy()
            mujoco.mj_integratePos(model, qk, dq, 1.0)
            jac[:, k] = (_unactuated_residual(model, data, qk, dofs) - r) / EQ_FD
        step = -np.linalg.lstsq(jac, r, rcond=None)[0]
        big = np.abs(step).max()
        if max_step is not None and big > max_step:
            step *= max_step / big
        full = np.zeros(model.nv)
        full[dofs] = step
        mujoco.mj_integratePos(model, q, full, 1.0)
    return q, float(np.abs(_unactuated_residual(model, data, q, dofs)).max())


def static_equilibrium(model: mujoco.MjModel, data: mujoco.MjData, q: np.ndarray) -> np.ndarray:
    """The standing pose near ``q`` in which the unactuated coordinates need no force.

    Newton on 9 coordinates (pelvis height, roll and pitch; both ankles, subtalars and MTPs)
    so that ``mj_inverse`` at rest needs zero vertical force and zero roll/pitch moment at
    the free joint and zero moment at the six ankle/subtalar joints beyond their AFO
    springs: the feet's soft contacts then carry the weight with the COP under the COM, and
    the actuated joints' torques (``actuator_solution``) are an exact equilibrium.
    """
    q = q.copy()
    q[2] = equilibrium_height(model, data, q)
    return equilibrium_newton(model, data, q)[0]


def standing_lqr_gain(
    model: mujoco.MjModel, q: np.ndarray, ctrl: np.ndarray, cfg: LqrStandConfig
) -> np.ndarray:
    """Discrete LQR gain ``(nu, 2 nv)`` of the whole body standing on its feet at rest in
    ``q`` under ``ctrl``, for one physics step (``mjd_transitionFD`` over ``opt.timestep``).

    Costs (``cfg``'s weights, normalised units): the horizontal offset of the whole-body COM
    from the mid-point of the two feet's COMs, the leg and upper-body joint angles, every
    velocity, and each torque as a fraction of its actuator's limit (servos scaled by
    ``upper_torque_weight``). Any config with those six weights will do (the squat's too).
    """
    nv, nu = model.nv, model.nu
    lim = model.actuator_ctrlrange[:, 1]
    work = mujoco.MjData(model)
    work.qpos[:] = q
    work.ctrl[:] = ctrl
    mujoco.mj_forward(model, work)
    a = np.zeros((2 * nv, 2 * nv))
    b = np.zeros((2 * nv, nu))
    # Joint limits are unilateral: at a joint sitting on its limit a centred difference
    # linearises half the limit's constraint stiffness as if it were a spring both ways
    # (README "Standing: diagnosis"). The linearisation runs with limits disabled.
    lin = copy.copy(model)
    lin.opt.disableflags |= int(mujoco.mjtDisableBit.mjDSBL_LIMIT)
    mujoco.mjd_transitionFD(lin, work, FD_EPS, True, a, b, None, None)
    # COM offset from the mid-point of the two feet (horizontal).
    jc = np.zeros((3, nv))
    mujoco.mj_jacSubtreeCom(model, work, jc, model.body(names.ROOT).id)
    jf = np.zeros((3, nv))
    for s in names.SIDES:
        jp = np.zeros((3, nv))
        mujoco.mj_jacBodyCom(model, work, jp, None, model.body(names.body("foot", s)).id)
        jf += 0.5 * jp
    jb = (jc - jf)[:2]
    qpos_cost = cfg.com_weight * jb.T @ jb
    legs = set(names.leg_joints("r") + names.leg_joints("l"))
    for j in names.JOINTS:
        d = model.joint(j).dofadr[0]
        qpos_cost[d, d] += cfg.leg_joint_weight if j in legs else cfg.upper_joint_weight
    qpos_cost[:6, :6] += np.eye(6) * 1e-3  # regularise the free joint
    q_cost = scipy.linalg.block_diag(qpos_cost, cfg.velocity_weight * np.eye(nv))
    r_diag = cfg.torque_weight / lim**2
    upper = np.array([model.actuator(i).name.startswith("servo_") for i in range(nu)])
    r_diag[upper] *= cfg.upper_torque_weight
    r_cost = np.diag(r_diag)
    p = scipy.linalg.solve_discrete_are(a, b, q_cost, r_cost)
    return np.linalg.solve(r_cost + b.T @ p @ b, b.T @ p @ a)


class LqrStand:
    """Whole-body LQR around the upright equilibrium (module docstring)."""

    def __init__(self, cfg: LqrStandConfig, params: HumanParams, model: mujoco.MjModel) -> None:
        self.cfg = cfg
        self.params = params
        self._lim = model.actuator_ctrlrange[:, 1].copy()

    def reset(self, model: mujoco.MjModel, data: mujoco.MjData, rng: np.random.Generator) -> None:
        """Find the equilibrium, linearise, solve the Riccati equation."""
        cfg = self.cfg
        work = mujoco.MjData(model)
        q0 = upright_qpos(
            model,
            self.params.standing_pelvis_height_m,
            float(data.qpos[0]),
            cfg.knee_flexion_deg,
            cfg.elbow_flexion_deg,
        )
        q0 = static_equilibrium(model, work, q0)
        work.qpos[:] = q0
        work.qvel[:] = 0.0
        work.qacc[:] = 0.0
        mujoco.mj_inverse(model, work)
        ctrl0, _ = actuator_solution(model, work)
        self.ctrl0 = np.clip(ctrl0, -self._lim, self._lim)
        self.q0 = q0
        nv = model.nv
        self.gain = standing_lqr_gain(model, q0, self.ctrl0, cfg)
        self._x = np.zeros(2 * nv)
        self._offset = np.zeros(nv)  # initial pose - equilibrium, faded out over settle_s
        mujoco.mj_differentiatePos(model, self._offset, 1.0, q0, data.qpos)
        self._offset[0:2] = 0.0  # the horizontal pelvis position is not a posture error
        self._t0 = float(data.time)

    def __call__(self, model: mujoco.MjModel, data: mujoco.MjData) -> np.ndarray:
        mujoco.mj_differentiatePos(model, self._x[: model.nv], 1.0, self.q0, data.qpos)
        self._x[model.nv :] = data.qvel
        c = self.cfg
        if c.push_impulse_n_s:
            eps = 0.5 * model.opt.timestep  # sample times accumulate rounding
            t = data.time + eps
            on = c.push_start_s <= t < c.push_start_s + c.push_duration_s
            data.qfrc_applied[0] = c.push_impulse_n_s / c.push_duration_s if on else 0.0
        ts = self.cfg.settle_s
        if ts > 0.0 and data.time - self._t0 < ts:
            r = (data.time - self._t0) / ts
            fade = 1.0 - r * r * (3.0 - 2.0 * r)  # smoothstep 1 -> 0
            rate = -6.0 * r * (1.0 - r) / ts
            self._x[: model.nv] -= fade * self._offset
            self._x[model.nv :] -= rate * self._offset
        u = self.ctrl0 - self.gain @ self._x
        return np.clip(u, -self._lim, self._lim)


def make_lqr_stand(
    cfg: LqrStandConfig, params: HumanParams, variant: str, model: mujoco.MjModel
) -> LqrStand:
    """``ControllerEntry.make`` of :class:`LqrStand`."""
    return LqrStand(cfg, params, model)


# --- walking playback (prescribed motion) -------------------------------------------------
#: Gait-table column -> model joint base name (sign +1: the table's conventions are
#: OpenSim's: hip and knee flexion +, ankle dorsiflexion +, shoulder flexion +, elbow flexion +).
GAIT_COLUMNS = {"hip": "hip_flexion", "knee": "knee_angle", "ankle": "ankle_angle",
                "shoulder": "arm_flex", "elbow": "elbow_flex"}  # fmt: skip


def gait_table() -> GaitTable:
    """[perry] normal-gait angles (``data/normal_gait_perry.csv``)."""
    text = resources.files("biosim.systems.human").joinpath("data", "normal_gait_perry.csv")
    return GaitTable.from_csv_text(
        text.read_text(), name="normal_gait_perry", source="[perry] (README)"
    )


@params_dataclass
class GaitPlaybackConfig:
    """Walking playback with inverse dynamics.

    Attributes:
        period_s: gait-cycle period (choice: 1.1 s, cadence 109 steps/min).
        speed_m_s: forward pelvis speed (choice, README "Walking inverse dynamics": the mean
            backward speed of the stance ankle relative to the pelvis in this playback).
        pelvis_height_offset_m: pelvis height relative to standing (choice 0: level).
    """

    period_s: bounded(0.3, 5.0) = 1.1
    speed_m_s: bounded(0.0, 3.0) = 0.95
    pelvis_height_offset_m: bounded(-0.3, 0.1) = 0.0


class GaitPlayback(JointTrajectoryMotion):
    """Prescribed walking (module docstring); trunk, neck, wrists and AFO joints held at 0."""

    def __init__(self, cfg: GaitPlaybackConfig, params: HumanParams, model: mujoco.MjModel):
        self.cfg = cfg
        self.params = params
        table = gait_table()
        right = GaitTrajectory(table, cfg.period_s)
        left = other_leg(right)
        self.joints_r = tuple(names.sided(GAIT_COLUMNS[c], "r") for c in table.joints)
        self.joints_l = tuple(names.sided(GAIT_COLUMNS[c], "l") for c in table.joints)
        self.right, self.left = right, left

        def traj(t: float) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
            a, b = right.evaluate(t), left.evaluate(t)
            return tuple(np.concatenate([x, y]) for x, y in zip(a, b, strict=True))

        super().__init__(model, self.joints_r + self.joints_l, traj)

    def reset(self, model: mujoco.MjModel, data: mujoco.MjData, rng: np.random.Generator) -> None:
        """Start from the upright pose at the origin; every undriven joint held at 0."""
        super().reset(model, data, rng)
        self._qpos[:] = upright_qpos(
            model, self.params.standing_pelvis_height_m + self.cfg.pelvis_height_offset_m
        )
        self._z = float(self._qpos[2])

    def prescribed_state(
        self, model: mujoco.MjModel, t: float
    ) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """``(qpos, qvel, qacc)`` at ``t``: the tables, and the pelvis at ``speed_m_s``."""
        qpos, qvel, qacc = super().prescribed_state(model, t)
        qpos[0:3] = (self.cfg.speed_m_s * t, 0.0, self._z)
        qvel[0:6] = (self.cfg.speed_m_s, 0.0, 0.0, 0.0, 0.0, 0.0)
        qacc[0:6] = 0.0
        return qpos, qvel, qacc


def make_gait_playback(
    cfg: GaitPlaybackConfig, params: HumanParams, variant: str, model: mujoco.MjModel
) -> GaitPlayback:
    """``ControllerEntry.make`` of :class:`GaitPlayback`."""
    return GaitPlayback(cfg, params, model)
