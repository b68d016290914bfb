"""Squat under the orthosis ([human34]), a forward simulation with both feet flat.

Controller ``squat``: the knee follows ``k(t) = k_min + A (1 - cos 2 pi f t)``; the hip
flexion, the lumbar flexion and the shoulder flexion follow the same sinusoid through fixed
ratios (so all are sinusoids at ``f``). The ankles, subtalars and MTPs carry only the passive
AFO springs, so their angles, the pelvis height and the pelvis pitch are not commanded: they
come out of the balance of the whole body on the feet's soft contacts.

* **Reference family.** At reset, along the knee range (every ``family_step_deg``), the
  quasi-static equilibrium posture: the commanded joints set, the pelvis placed so the feet
  keep their pose on the floor, then damped Newton on the pelvis height, roll and pitch and
  the six AFO joints until ``mj_inverse`` at rest needs no force on those coordinates (the
  feet's contacts carry the weight with the COP under the COM, the AFO springs balance the
  ankle moments: :func:`balance_posture`). Each posture's actuator torques (least squares of
  ``mj_inverse``, clipped) are the feed-forward. Postures are splined in the knee angle;
  the reference velocity is the spline's slope times the knee rate.
* **Feed-forward.** The family's equilibrium torques at the reference knee angle, plus the
  reference motion's inverse dynamics (:meth:`Squat.dynamic_ff`: rigid feet, the change of
  the two feet's ground wrenches balancing the unactuated rows).
* **Feedback.** The whole-body LQR of ``lqr_stand`` (its cost structure; linearised with the
  feet's soft contacts and the joint limits disabled), computed at ``gain_postures``
  postures of the family and interpolated linearly in the reference knee angle, plus a
  knee PD. ``u = u_ff - K(k) [q - q_ref, qd - qd_ref] - PD_knee``, every torque clipped to
  its actuator's limit. The knee PD is needed because the soft contacts' linearisation has
  slow modes (time constants 0.3-0.5 s) that no actuator moves, the feet's tangential slip
  (soft friction has no tangential stiffness); the LQR leaves the shank rotation that
  a moving reference asks for in them, and without the PD the knee lags the command by
  10-45 deg (README "Squat").

Why the knee range is 5..45 deg and not 5..85 deg (README "Squat"): with a passive ankle the
AFO spring's moment ``2 k_a a`` must equal ``m g`` times the COP's distance ahead of the
ankles, so the COP lies ``2 k_a / (m g) = 0.37 m/rad`` times the dorsiflexion ahead of them.
The dorsiflexion a deep squat needs puts the COP on the forefoot's front edge (0.141 m ahead)
and unloads the heels from 60-65 deg of knee flexion on, even with the hips at 90 deg, the
lumbar flexed and the arms reaching forward; no feet-flat equilibrium exists at 85 deg.
"""

from __future__ import annotations

import copy
import math
from typing import Any

import mujoco
import numpy as np
from scipy.interpolate import CubicSpline

from biosim.core.checks import PaperCheck
from biosim.core.contact import STANCE_ON_N
from biosim.core.inverse import actuator_solution
from biosim.core.record import RunData, replay
from biosim.core.schema import Bool, bounded, bounded_int, params_dataclass
from biosim.errors import ConfigError
from biosim.systems.human import names
from biosim.systems.human.balance import (
    no_fall_check,
    only_feet_touch_check,
    zmp_inside_check,
)
from biosim.systems.human.controllers import (
    equilibrium_newton,
    standing_lqr_gain,
    static_equilibrium,
    unactuated_dofs,
    upright_qpos,
)
from biosim.systems.human.dynamics import grf_estimate
from biosim.systems.human.params import HumanParams

#: Damped Newton of :func:`balance_posture`: iterations and largest step per iteration (rad
#: or m); threshold and finite-difference step as ``controllers.equilibrium_newton``.
NEWTON_ITERATIONS = 80
NEWTON_MAX_STEP = 0.01
#: Finite-difference step of the linearisation (as ``lqr_stand``).
FD_EPS = 1e-6
#: Spacing (s) of the samples at which the metrics evaluate the estimator (choice: 100 Hz,
#: 200 samples per 0.5 Hz cycle; the numpy estimator costs tens of ms per call).
ESTIMATOR_EVERY_S = 0.01
#: Sole boxes of a foot that must both carry load for the foot to be flat.
SOLE_BOXES = ("heel", "forefoot")


@params_dataclass
class SquatConfig:
    """Squat controller (module docstring). Angles in degrees (OpenSim signs: flexion +).

    Attributes:
        frequency_hz: squat frequency (choice: 0.5 Hz).
        knee_min_deg: knee flexion at the top (choice: 5 deg, the standing posture off the
            0-deg limit; the run must start there, ``initial.knee_flexion_deg``).
        knee_amplitude_deg: half the knee's peak-to-peak range (choice: 20 deg, so the knee
            runs 5..45 deg: README "Squat", why not 5..85).
        hip_per_knee: hip flexion added per degree of knee flexion (choice: 2.0; the trunk
            leans forward so that the COM stays over the ankles and the passive ankles
            hardly move: 3.7 deg standing, 5.8 deg at the bottom).
        lumbar_flexion_bottom_deg: lumbar flexion at the bottom (choice: 30 deg), linear in
            the knee angle in between.
        arm_flexion_bottom_deg: shoulder flexion at the bottom (choice: 45 deg, arms reach
            forward), linear in the knee angle.
        elbow_flexion_deg: elbow flexion held throughout (choice: 10 deg, off the limit).
        family_step_deg: knee spacing of the precomputed equilibrium postures (choice).
        gain_postures: number of postures at which the LQR gain is computed, equally spaced
            over the knee range (choice: 3); linear interpolation in between.
        com_weight, leg_joint_weight, upper_joint_weight, velocity_weight, torque_weight,
            upper_torque_weight: the LQR costs, as in ``lqr_stand`` (normalised units: rad,
            m, torque / limit; choice: the ``lqr_stand`` values but joint weights 100 and
            velocity weight 2, README "Squat").
        dynamic_feedforward: add the reference motion's inverse dynamics to the
            feed-forward (:meth:`Squat.dynamic_ff`; choice: on).
        knee_kp_n_m_per_rad, knee_kd_n_m_s_per_rad: knee PD on the knee's tracking error,
            added to the LQR (choice: 1000 N m/rad and 20 N m s/rad, README "Squat").
    """

    frequency_hz: bounded(0.05, 2.0) = 0.5
    knee_min_deg: bounded(0.0, 30.0) = 5.0
    knee_amplitude_deg: bounded(1.0, 40.0) = 20.0
    hip_per_knee: bounded(0.0, 3.0) = 2.0
    lumbar_flexion_bottom_deg: bounded(0.0, 60.0) = 30.0
    arm_flexion_bottom_deg: bounded(0.0, 120.0) = 45.0
    elbow_flexion_deg: bounded(0.0, 60.0) = 10.0
    family_step_deg: bounded(0.5, 10.0) = 2.5
    gain_postures: bounded_int(1, 9) = 3
    com_weight: bounded(0.0, 1e8) = 1e4
    leg_joint_weight: bounded(0.0, 1e6) = 100.0
    upper_joint_weight: bounded(0.0, 1e6) = 100.0
    velocity_weight: bounded(0.0, 1e6) = 2.0
    torque_weight: bounded(1e-6, 1e6) = 1.0
    upper_torque_weight: bounded(1e-3, 1e3) = 1.0
    dynamic_feedforward: Bool = True
    knee_kp_n_m_per_rad: bounded(0.0, 1e4) = 1000.0
    knee_kd_n_m_s_per_rad: bounded(0.0, 1e3) = 20.0


def balance_posture(
    model: mujoco.MjModel, data: mujoco.MjData, q: np.ndarray
) -> tuple[np.ndarray, float]:
    """The static equilibrium near ``q`` (the unknowns of ``controllers.static_equilibrium``:
    pelvis height, roll, pitch and the six AFO joints), by Newton with every step cut to
    ``NEWTON_MAX_STEP`` so the feet never leave the floor while it converges.

    Returns:
        ``(q, worst residual)`` (N or N m).
    """
    return equilibrium_newton(model, data, q, NEWTON_ITERATIONS, NEWTON_MAX_STEP)


def _feet_pose(model, data, q) -> tuple[np.ndarray, np.ndarray]:
    """Mid-point of the two foot frames and the right foot's rotation."""
    data.qpos[:] = q
    mujoco.mj_kinematics(model, data)
    fr, fl = (model.body(names.body("foot", s)).id for s in ("r", "l"))
    return 0.5 * (data.xpos[fr] + data.xpos[fl]), data.xmat[fr].reshape(3, 3).copy()


def _place(model, data, q, pos, rot) -> np.ndarray:
    """``q`` with the pelvis moved so the feet have the pose ``(pos, rot)``."""
    q = q.copy()
    q[0:3] = 0.0
    q[3:7] = (1.0, 0.0, 0.0, 0.0)
    p_f, r_f = _feet_pose(model, data, q)
    r_p = rot @ r_f.T
    q[0:3] = pos - r_p @ p_f
    mujoco.mju_mat2Quat(q[3:7], r_p.ravel())
    return q


class Squat:
    """Squat tracking (module docstring)."""

    def __init__(self, cfg: SquatConfig, params: HumanParams, model: mujoco.MjModel) -> None:
        self.cfg = cfg
        self.params = params
        self._lim = model.actuator_ctrlrange[:, 1].copy()

    # --- the reference family ------------------------------------------------------------
    def commanded(self, model: mujoco.MjModel, q: np.ndarray, knee_deg: float) -> np.ndarray:
        """``q`` with the commanded joints set for knee flexion ``knee_deg``."""
        c = self.cfg
        span = max(2.0 * c.knee_amplitude_deg, 1e-9)
        f = (knee_deg - c.knee_min_deg) / span
        q = q.copy()
        adr = lambda j: model.joint(j).qposadr[0]  # noqa: E731
        for s in names.SIDES:
            q[adr(names.sided("knee_angle", s))] = math.radians(knee_deg)
            q[adr(names.sided("hip_flexion", s))] = self._hip0 + math.radians(
                c.hip_per_knee * (knee_deg - c.knee_min_deg)
            )
            q[adr(names.sided("arm_flex", s))] = math.radians(c.arm_flexion_bottom_deg * f)
        q[adr("lumbar_extension")] = -math.radians(c.lumbar_flexion_bottom_deg * f)
        return q

    def _family(self, model: mujoco.MjModel, x0: float) -> None:
        c = self.cfg
        work = mujoco.MjData(model)
        q0 = upright_qpos(
            model,
            self.params.standing_pelvis_height_m,
            x0,
            c.knee_min_deg,
            c.elbow_flexion_deg,
        )
        q0 = static_equilibrium(model, work, q0)
        self._hip0 = float(q0[model.joint("hip_flexion_r").qposadr[0]])
        pos, rot = _feet_pose(model, work, q0)
        n = max(2, int(math.ceil(2.0 * c.knee_amplitude_deg / c.family_step_deg)) + 1)
        knees = np.linspace(c.knee_min_deg, c.knee_min_deg + 2.0 * c.knee_amplitude_deg, n)
        tangents, ctrls, qs = [], [], []
        q = q0
        for k in knees:
            q = _place(model, work, self.commanded(model, q, float(k)), pos, rot)
            q, worst = balance_posture(model, work, q)
            # Newton moved the pelvis pitch, which swings the feet: a horizontal shift of
            # the whole body (no change of the equilibrium on flat ground) puts them back.
            q[0:2] += (pos - _feet_pose(model, work, q)[0])[:2]
            if worst > 1e-3:
                raise ConfigError(
                    "controller.knee_amplitude_deg",
                    c.knee_amplitude_deg,
                    f"a knee range with feet-flat static equilibria (none found at knee "
                    f"{k:.1f} deg, residual {worst:.3g} N)",
                )
            work.qpos[:] = q
            work.qvel[:] = 0.0
            work.qacc[:] = 0.0
            mujoco.mj_inverse(model, work)
            u, _ = actuator_solution(model, work)
            v = np.zeros(model.nv)
            mujoco.mj_differentiatePos(model, v, 1.0, q0, q)
            tangents.append(v)
            ctrls.append(np.clip(u, -self._lim, self._lim))
            qs.append(q.copy())
        self.q0 = q0
        self.knees = knees
        self.postures = np.array(qs)
        self._path = CubicSpline(knees, np.array(tangents), axis=0)
        self._dpath = self._path.derivative()
        self._ddpath = self._path.derivative(2)
        self._ff = CubicSpline(knees, np.array(ctrls), axis=0)

    # --- LQR -----------------------------------------------------------------------------
    def _gain(self, model: mujoco.MjModel, q: np.ndarray, ctrl: np.ndarray) -> np.ndarray:
        return standing_lqr_gain(model, q, ctrl, self.cfg)

    def reset(self, model: mujoco.MjModel, data: mujoco.MjData, rng: np.random.Generator) -> None:
        """Build the reference family and the scheduled LQR gains."""
        c = self.cfg
        self._family(model, float(data.qpos[0]))
        n = int(c.gain_postures)
        self.gain_knees = np.linspace(self.knees[0], self.knees[-1], n)
        self.gains = []
        for k in self.gain_knees:
            q, _, _ = self.reference(model, float(k), 0.0)
            self.gains.append(self._gain(model, q, self._ff(k)))
        self._setup_dynamic_ff(model)
        self._act_dof = model.jnt_dofadr[model.actuator_trnid[:, 0]]
        self._knee_act = np.array(
            [model.actuator(names.motor(names.sided("knee_angle", s))).id for s in names.SIDES]
        )
        self._t0 = float(data.time)
        self._x = np.zeros(2 * model.nv)
        self._q = np.zeros(model.nq)

    # --- run time ------------------------------------------------------------------------
    def knee_reference(self, t: float) -> tuple[float, float, float]:
        """Commanded knee flexion (deg), its rate (deg/s) and acceleration (deg/s^2)."""
        c = self.cfg
        w = 2.0 * math.pi * c.frequency_hz
        ph = w * (t - self._t0)
        return (
            c.knee_min_deg + c.knee_amplitude_deg * (1.0 - math.cos(ph)),
            c.knee_amplitude_deg * w * math.sin(ph),
            c.knee_amplitude_deg * w * w * math.cos(ph),
        )

    def reference(
        self, model: mujoco.MjModel, knee_deg: float, rate_deg_s: float, acc_deg_s2: float = 0.0
    ) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """``(qpos, qvel, qacc)`` of the family at knee ``knee_deg`` moving at ``rate_deg_s``
        and accelerating at ``acc_deg_s2``."""
        k = float(np.clip(knee_deg, self.knees[0], self.knees[-1]))
        q = self.q0.copy()
        mujoco.mj_integratePos(model, q, self._path(k), 1.0)
        slope = self._dpath(k)
        return q, slope * rate_deg_s, self._ddpath(k) * rate_deg_s**2 + slope * acc_deg_s2

    def _setup_dynamic_ff(self, model: mujoco.MjModel) -> None:
        free = copy.copy(model)
        free.opt.disableflags |= int(mujoco.mjtDisableBit.mjDSBL_CONSTRAINT)
        self._free = free
        self._free_data = mujoco.MjData(free)
        self._unact = unactuated_dofs(model)
        self._moment = np.zeros((model.nu, model.nv))
        self._feet = [model.body(names.body("foot", s)).id for s in names.SIDES]
        self._jac = np.zeros((6, model.nv))
        self._jt = np.zeros((model.nv, 6 * len(self._feet)))  # both feet's Jacobians^T
        # Each actuator on one hinge with a scalar gear (the orthosis motors and the servos):
        # the actuator solution is then the joint's force over the gear.
        one_joint = (model.actuator_trntype == mujoco.mjtTrn.mjTRN_JOINT).all() and np.all(
            model.jnt_type[model.actuator_trnid[:, 0]] == mujoco.mjtJoint.mjJNT_HINGE
        )
        self._act_dofs = model.jnt_dofadr[model.actuator_trnid[:, 0]]
        self._act_gear = model.actuator_gear[:, 0].copy() if one_joint else None

    def dynamic_ff(
        self, model: mujoco.MjModel, q: np.ndarray, qd: np.ndarray, qdd: np.ndarray
    ) -> np.ndarray:
        """Actuator torques (nu,) for the dynamic part of the reference motion.

        The inertial generalized force ``M qdd + bias(q, qd) - bias(q, 0)`` plus the joint
        damping (``mj_inverse`` without constraints at ``(q, qd, qdd)`` minus at rest) is
        shared between the actuators and a change of the two feet's ground wrenches: the
        wrench change balances the 12 unactuated rows (free joint and AFO joints, least
        squares, rigid feet), the actuators supply what is left on their joints.
        """
        f, d = self._free, self._free_data
        d.qpos[:] = q
        d.qvel[:] = qd
        d.qacc[:] = qdd
        mujoco.mj_inverse(f, d)
        h = d.qfrc_inverse.copy()
        d.qvel[:] = 0.0
        d.qacc[:] = 0.0
        mujoco.mj_inverse(f, d)
        h -= d.qfrc_inverse
        jt = self._jt  # every column rewritten below
        for i, b in enumerate(self._feet):
            mujoco.mj_jacBodyCom(f, d, self._jac[:3], self._jac[3:], b)
            jt[:, 6 * i : 6 * i + 6] = self._jac.T
        dl = np.linalg.lstsq(jt[self._unact], h[self._unact], rcond=None)[0]
        need = h - jt @ dl
        if self._act_gear is not None:  # one joint per actuator: the least squares is exact
            return need[self._act_dofs] / self._act_gear
        mujoco.mju_sparse2dense(
            self._moment,
            d.actuator_moment,
            d.moment_rownnz,
            d.moment_rowadr,
            d.moment_colind,
        )
        return np.linalg.lstsq(self._moment.T, need, rcond=None)[0]

    def _gain_at(self, knee_deg: float) -> np.ndarray:
        g = self.gain_knees
        if len(g) == 1:
            return self.gains[0]
        i = int(np.clip(np.searchsorted(g, knee_deg) - 1, 0, len(g) - 2))
        w = float(np.clip((knee_deg - g[i]) / (g[i + 1] - g[i]), 0.0, 1.0))
        return (1.0 - w) * self.gains[i] + w * self.gains[i + 1]

    def __call__(self, model: mujoco.MjModel, data: mujoco.MjData) -> np.ndarray:
        k, kd, kdd = self.knee_reference(float(data.time))
        q_ref, qd_ref, qdd_ref = self.reference(model, k, kd, kdd)
        nv = model.nv
        mujoco.mj_differentiatePos(model, self._x[:nv], 1.0, q_ref, data.qpos)
        self._x[nv:] = data.qvel - qd_ref
        u = self._ff(np.clip(k, self.knees[0], self.knees[-1])) - self._gain_at(k) @ self._x
        if self.cfg.dynamic_feedforward:
            u += self.dynamic_ff(model, q_ref, qd_ref, qdd_ref)
        if self.cfg.knee_kp_n_m_per_rad or self.cfg.knee_kd_n_m_s_per_rad:
            kn = self._knee_act
            u[kn] -= self.cfg.knee_kp_n_m_per_rad * self._x[self._act_dof[kn]]
            u[kn] -= self.cfg.knee_kd_n_m_s_per_rad * self._x[nv + self._act_dof[kn]]
        return np.clip(u, -self._lim, self._lim)


def make_squat(cfg: SquatConfig, params: HumanParams, variant: str, model: mujoco.MjModel) -> Squat:
    """``ControllerEntry.make`` of :class:`Squat`."""
    return Squat(cfg, params, model)


# --- metrics --------------------------------------------------------------------------------
def _sole_geoms(model: mujoco.MjModel) -> dict[str, int]:
    return {f"{b}_{s}": model.geom(f"{b}_{s}").id for s in names.SIDES for b in SOLE_BOXES}


def squat_metrics(run: RunData) -> dict[str, Any]:
    """GRF estimator vs the contact wrench, the static baseline, feet-flat and tracking.

    Every recorded sample is replayed through ``mj_forward`` (the recorded qpos, qvel, ctrl
    and qfrc_applied): its ``qacc`` is the acceleration consistent with the contact forces
    of that state. The estimator :func:`dynamics.grf_estimate` gets only ``(q, qd, qdd)``
    (every ``ESTIMATOR_EVERY_S``); the contact wrench is the recorded sum of both feet's
    ground wrenches (MuJoCo's contact solver, the same replayed state). The static baseline
    is the estimator with ``a = alpha = omega = 0``: force ``-m g``, moment ``c x (-m g)``.
    Moments are taken about ``p``, the mid-point of the two ankle joints at t = 0. Force
    errors are normalised by the peak contact-force magnitude over the run, moment errors by
    ``m g`` times the foot length (heel edge to toe tip, from the sole geometry).
    """
    m = run.model
    arr = run.arrays
    t = arr["time"]
    n = len(t)
    data = mujoco.MjData(m)
    g = np.asarray(m.opt.gravity, dtype=float)
    mass = float(m.body_subtreemass[1])
    weight = mass * float(np.linalg.norm(g))
    feet = [names.foot_group(s) for s in names.SIDES]
    contact = sum(
        np.concatenate([run.signal(f"grf_{f}_n"), run.signal(f"grf_moment_{f}_n_m")], axis=1)
        for f in feet
    )
    dt = float(np.median(np.diff(t))) if n > 1 else 1.0
    every = max(1, int(round(ESTIMATOR_EVERY_S / dt)))
    rows = np.arange(0, n, every)
    soles = _sole_geoms(m)
    sole_force = {k: np.zeros(n) for k in soles}
    est = np.zeros((len(rows), 6))
    static = np.zeros((len(rows), 6))
    f6 = np.zeros(6)
    ankles = [m.joint(names.sided("ankle_angle", s)).id for s in names.SIDES]
    j = 0
    for i in range(n):
        replay(m, arr, i, data)
        if i == 0:
            point = data.xanchor[ankles].mean(axis=0).copy()
            length = _foot_length(m, data)
        if j < len(rows) and rows[j] == i:
            est[j] = grf_estimate(m, data.qpos, data.qvel, data.qacc)
            static[j, :3] = -mass * g
            static[j, 3:] = np.cross(data.subtree_com[1], -mass * g)
            j += 1
        for c in range(data.ncon):
            geom = data.contact.geom[c]
            for name, gid in soles.items():
                if gid in geom:
                    mujoco.mj_contactForce(m, data, c, f6)
                    sole_force[name][i] += f6[0]

    def about_point(w: np.ndarray) -> np.ndarray:
        return w[:, 3:] - np.cross(point, w[:, :3])

    ref = contact[rows]
    f_peak = float(np.linalg.norm(ref[:, :3], axis=1).max())
    m_ref = about_point(ref)
    m_peak = float(np.linalg.norm(m_ref, axis=1).max())

    def errors(w: np.ndarray) -> tuple[float, float, float]:
        df = np.linalg.norm(w[:, :3] - ref[:, :3], axis=1).max()
        dm = np.linalg.norm(about_point(w) - m_ref, axis=1).max()
        return float(df / f_peak), float(dm / (weight * length)), float(dm / m_peak)

    fe, me, mp = errors(est)
    fs, ms, msp = errors(static)
    com = run.signal("com_m")
    acc = (com[2:, 2] - 2.0 * com[1:-1, 2] + com[:-2, 2]) / dt**2  # finite differences
    knee = np.degrees(run.qpos_of("knee_angle_r"))
    cfg = run.config.controller
    ref_knee = cfg.knee_min_deg + cfg.knee_amplitude_deg * (
        1.0 - np.cos(2.0 * math.pi * cfg.frequency_hz * (t - t[0]))
    )
    return {
        "grf_point_m": point.tolist(),
        "foot_length_m": length,
        "grf_samples": len(rows),
        "contact_force_peak_n": f_peak,
        "contact_moment_about_point_peak_n_m": m_peak,
        "grf_force_rel_error": fe,
        "grf_moment_rel_error": me,
        "grf_moment_rel_error_of_peak": mp,
        "static_force_rel_error": fs,
        "static_moment_rel_error": ms,
        "static_moment_rel_error_of_peak": msp,
        "com_vertical_acc_peak_over_g": float(np.abs(acc).max() / np.linalg.norm(g)),
        "knee_range_deg": float(knee.max() - knee.min()),
        "knee_range_commanded_deg": float(2.0 * cfg.knee_amplitude_deg),
        "knee_range_error_deg": float(knee.max() - knee.min() - 2.0 * cfg.knee_amplitude_deg),
        "knee_range_over_commanded": float(
            (knee.max() - knee.min()) / (2.0 * cfg.knee_amplitude_deg)
        ),
        "knee_min_deg": float(knee.min()),
        "knee_max_deg": float(knee.max()),
        "knee_tracking_error_max_deg": float(np.abs(knee - ref_knee).max()),
        "sole_box_force_min_n": float(min(v.min() for v in sole_force.values())),
        "sole_box_force_min_by_box_n": {k: float(v.min()) for k, v in sole_force.items()},
    }


def _foot_length(model: mujoco.MjModel, data: mujoco.MjData) -> float:
    """Heel edge to toe tip (m) of the right foot along its long axis, from the box geoms."""
    xs = []
    axis = data.xmat[model.body(names.body("foot", "r")).id].reshape(3, 3)[:, 0]
    for g in ("heel_r", "forefoot_r", "toe_pad_r"):
        gid = model.geom(g).id
        half = model.geom_size[gid][0]
        c = data.geom_xpos[gid] @ axis
        xs += [c - half, c + half]
    return float(max(xs) - min(xs))


# --- checks ----------------------------------------------------------------------------------
#: Largest error of the GRF estimator, as a fraction (choice: 1 %).
GRF_TOLERANCE = 0.01
#: Measured knee range within this fraction of the commanded one (choice: 15 %). The range
#: grows with a finer physics step (40.5, 43.0, 43.8, 44.6 deg at 1, 0.5, 0.25, 0.125 ms:
#: the knee lags the command and overshoots its reversal, README "Squat"), so the band says
#: the squat reaches the commanded depth at every step, not how well the knee is tracked.
KNEE_RANGE_TOLERANCE = 0.15
#: Least normal force (N) on each heel and forefoot box at every sample: the foot is flat
#: (choice: the stance threshold of :mod:`biosim.core.contact`).
FLAT_FOOT_MIN_N = STANCE_ON_N


def _is_squat(cfg: Any) -> bool:
    return cfg.controller_name == "squat" and cfg.params.floor_contact


SQUAT_CHECKS = (
    PaperCheck(
        name="squat_grf_force_estimate",
        source="[human34] Eq. 3 (corrected: F = sum m_i (a_i - g)) (derived)",
        description="max |estimated - both feet's contact force| / peak contact force",
        unit="-",
        paper_value=0.0,
        tolerance=GRF_TOLERANCE,
        tolerance_kind="abs",
        comparison="at_most",
        metric="grf_force_rel_error",
        applies=_is_squat,
    ),
    PaperCheck(
        name="squat_grf_moment_estimate",
        source="[human34] Eq. 4 (corrected: with the r_i x m_i (a_i - g) terms) (derived)",
        description="max |estimated - contact moment| about the ankles' mid-point at t = 0, "
        "/ (m g x foot length)",
        unit="-",
        paper_value=0.0,
        tolerance=GRF_TOLERANCE,
        tolerance_kind="abs",
        comparison="at_most",
        metric="grf_moment_rel_error",
        applies=_is_squat,
    ),
    PaperCheck(
        name="squat_static_estimate_force",
        source="(derived) the same error of the static estimate -m g (a = alpha = omega = 0)",
        description="max |-m g - contact force| / peak contact force (must exceed 1 %)",
        unit="-",
        paper_value=0.0,
        tolerance=GRF_TOLERANCE,
        tolerance_kind="abs",
        comparison="at_most",
        kind="report",
        metric="static_force_rel_error",
        applies=_is_squat,
    ),
    PaperCheck(
        name="squat_com_vertical_acceleration",
        source="(derived) the squat's dynamics: peak |c_z''| / g, finite differences",
        description="peak vertical COM acceleration / g",
        unit="-",
        paper_value=0.1,
        tolerance=0.5,
        kind="report",
        metric="com_vertical_acc_peak_over_g",
        applies=_is_squat,
    ),
    PaperCheck(
        name="squat_knee_range",
        source="(choice) the squat reaches its depth: knee range within 15 % of the command",
        description="knee range (max - min) / commanded range",
        unit="-",
        paper_value=1.0,
        tolerance=KNEE_RANGE_TOLERANCE,
        metric="knee_range_over_commanded",
        applies=_is_squat,
    ),
    PaperCheck(
        name="squat_feet_flat",
        source="(choice) feet flat: every heel and forefoot box loaded at every sample",
        description="least normal force on a heel or forefoot box over the run",
        unit="N",
        paper_value=FLAT_FOOT_MIN_N,
        tolerance=0.0,
        tolerance_kind="abs",
        comparison="at_least",
        metric="sole_box_force_min_n",
        applies=_is_squat,
    ),
    zmp_inside_check("squat_zmp_inside_support", _is_squat),
    only_feet_touch_check("squat_only_feet_touch", _is_squat),
    no_fall_check("squat_no_fall", _is_squat),
)
