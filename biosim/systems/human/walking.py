"""Assisted and free walking of the human under the orthosis (forward simulation).

Controller ``assisted_walk`` (README "Assisted walking"):

* **Orthosis (8 motors).** Hip flexion and knee follow the [perry] normal-gait angles
  (``data/normal_gait_perry.csv``, the same table as ``gait_playback``) on a gait-table
  clock of period ``period_s``, the left leg half a cycle after the right. The amplitude is
  faded in from the standing posture along a smoothstep over ``ramp_cycles`` cycles after
  ``start_s``. Each joint has PD tracking plus the gravity/Coriolis feed-forward of the
  limb (``qfrc_bias`` of the joint, ``gravity_ff``). Hip adduction and rotation are PD
  to 0. On the stance legs (weighted by each foot's share of the measured normal force), the
  hip flexion and adduction motors also hold the pelvis level (``pelvis_kp``/``pelvis_kd``
  on pelvis pitch and roll): the hip strategy of a walking orthosis. Every torque is clipped
  to the motor's limit. The AFO (ankle, subtalar, MTP) stays passive.
* **Upper body (20 servos).** PD on the joint angles: trunk and neck to 0, shoulders and
  elbows to the table's arm columns, the rest to 0 (the user's voluntary upper body).
* **Body-weight-support harness** (``params.walk_aids``). One vertical force motor on the
  pelvis free joint, ``ctrl = bws_fraction x m g`` (constant, lift only, force-limited by
  ``params.harness_force_limit_n``). Its work is reported.
* **Pelvis stabiliser** (``params.walk_aids``): the harness frame or walker. Four motors on
  the free joint: a lateral spring-damper on the pelvis y position and a torsional one on
  roll, pitch and yaw (stated gains, force-limited, their work reported). The forward and
  vertical pelvis motion is free: the forward speed emerges from the legs.

Steps are counted from foot touchdown events of the recorded normal forces
(:func:`count_steps`); a fall is the first sample with the pelvis below
``FALL_HEIGHT_FRACTION`` of its standing height or any ground force on a non-foot segment.
"""

from __future__ import annotations

import math
from typing import Any

import mujoco
import numpy as np

from biosim.common.gait import GaitTrajectory, other_leg
from biosim.core.checks import PaperCheck
from biosim.core.contact import ContactReader, stance_events, stance_from_force
from biosim.core.record import RunData
from biosim.core.schema import Bool, bounded, params_dataclass
from biosim.systems.human import names
from biosim.systems.human.builder import WALK_AID_DOFS, contact_groups
from biosim.systems.human.controllers import GAIT_COLUMNS, gait_table, upright_qpos
from biosim.systems.human.params import HumanParams

#: Balance kept: pelvis above this fraction of its standing height (acceptance choice: 0.8).
FALL_HEIGHT_FRACTION = 0.8
#: Gates of ``human_walk`` (acceptance choices): consecutive steps and mean forward speed.
MIN_STEPS = 10
MIN_SPEED_M_S = 0.3
#: A touchdown counts as a step after at least this long in swing (choice: a scuff of the
#: swing foot is shorter).
MIN_SWING_S = 0.15


@params_dataclass
class AssistedWalkConfig:
    """Walking under the orthosis (module docstring).

    Attributes:
        period_s: gait-cycle period of the table clock (choice: 1.4 s, a slow cadence of
            86 steps/min as in powered-exoskeleton gait).
        start_s: quiet standing before the clock starts.
        start_phase: gait-cycle fraction of the right leg when the clock starts (choice:
            0.31, the right leg in mid stance, hip 0 and knee 5 deg, nearest the standing
            posture, the left leg in swing).
        ramp_cycles: the table amplitude fades in over this many cycles (smoothstep).
        hip_kp_n_m_per_rad, hip_kd_n_m_s_per_rad: hip flexion PD.
        knee_kp_n_m_per_rad, knee_kd_n_m_s_per_rad: knee PD.
        frontal_kp_n_m_per_rad, frontal_kd_n_m_s_per_rad: hip adduction and rotation PD to 0.
        gravity_ff: add each orthosis joint's ``qfrc_bias`` (limb gravity and Coriolis).
        pelvis_kp_n_m_per_rad, pelvis_kd_n_m_s_per_rad: stance-hip pelvis pitch/roll hold.
        trunk_kp_n_m_per_rad, trunk_kd_n_m_s_per_rad: lumbar and neck servos.
        arm_kp_n_m_per_rad, arm_kd_n_m_s_per_rad: arm servos.
        bws_fraction: share of body weight the harness carries (choice: 30 %, a typical
            body-weight-support setting).
        stab_lateral_kp_n_per_m, stab_lateral_kd_n_s_per_m: stabiliser on pelvis y.
        stab_rot_kp_n_m_per_rad, stab_rot_kd_n_m_s_per_rad: stabiliser on roll/pitch/yaw.
    """

    period_s: bounded(0.6, 5.0) = 1.4
    start_s: bounded(0.0, 5.0) = 0.3
    start_phase: bounded(0.0, 1.0) = 0.31
    ramp_cycles: bounded(0.0, 10.0) = 0.5
    hip_kp_n_m_per_rad: bounded(0.0, 1e4) = 400.0
    hip_kd_n_m_s_per_rad: bounded(0.0, 1e3) = 20.0
    knee_kp_n_m_per_rad: bounded(0.0, 1e4) = 300.0
    knee_kd_n_m_s_per_rad: bounded(0.0, 1e3) = 15.0
    frontal_kp_n_m_per_rad: bounded(0.0, 1e4) = 300.0
    frontal_kd_n_m_s_per_rad: bounded(0.0, 1e3) = 15.0
    gravity_ff: Bool = True
    pelvis_kp_n_m_per_rad: bounded(0.0, 1e4) = 300.0
    pelvis_kd_n_m_s_per_rad: bounded(0.0, 1e3) = 30.0
    trunk_kp_n_m_per_rad: bounded(0.0, 1e4) = 300.0
    trunk_kd_n_m_s_per_rad: bounded(0.0, 1e3) = 30.0
    arm_kp_n_m_per_rad: bounded(0.0, 1e4) = 30.0
    arm_kd_n_m_s_per_rad: bounded(0.0, 1e3) = 3.0
    bws_fraction: bounded(0.0, 0.6) = 0.3
    stab_lateral_kp_n_per_m: bounded(0.0, 1e5) = 1000.0
    stab_lateral_kd_n_s_per_m: bounded(0.0, 1e4) = 200.0
    stab_rot_kp_n_m_per_rad: bounded(0.0, 1e5) = 400.0
    stab_rot_kd_n_m_s_per_rad: bounded(0.0, 1e4) = 40.0


def _smoothstep(x: float) -> float:
    x = min(max(x, 0.0), 1.0)
    return x * x * (3.0 - 2.0 * x)


def _pelvis_angles(quat: np.ndarray) -> np.ndarray:
    """Rotation vector (roll, pitch, yaw about the pelvis axes) of the pelvis orientation."""
    rv = np.zeros(3)
    mujoco.mju_quat2Vel(rv, np.asarray(quat, dtype=float), 1.0)
    return rv


class AssistedWalk:
    """The walking controller (module docstring)."""

    def __init__(self, cfg: AssistedWalkConfig, params: HumanParams, model: mujoco.MjModel):
        self.cfg = cfg
        self.params = params
        table = gait_table()
        self.right = GaitTrajectory(table, cfg.period_s)
        self.left = other_leg(self.right)
        self._cols = {c: table.joint_index(c) for c in ("hip", "knee", "shoulder", "elbow")}
        self._lim = model.actuator_ctrlrange.copy()
        self._reader = ContactReader(model, contact_groups(params, ""))
        self._feet = [self._reader.names.index(names.foot_group(s)) for s in names.SIDES]
        self._act = {model.actuator(i).name: i for i in range(model.nu)}
        self.has_aids = names.HARNESS in self._act
        self.mass_kg = float(model.body_subtreemass[1])
        self.harness_n = cfg.bws_fraction * self.mass_kg * float(np.linalg.norm(model.opt.gravity))
        # (actuator, qpos address, dof address, kp, kd) of every PD-held joint
        self._pd = []
        for j in (*names.UPPER_BODY_JOINTS, *(names.orthosis_joints(s)[1] for s in names.SIDES),
                  *(names.orthosis_joints(s)[2] for s in names.SIDES)):  # fmt: skip
            trunk = j in names.LUMBAR or j in names.NECK
            hip = j.startswith("hip_")
            kp = (cfg.frontal_kp_n_m_per_rad if hip else cfg.trunk_kp_n_m_per_rad if trunk
                  else cfg.arm_kp_n_m_per_rad)  # fmt: skip
            kd = (cfg.frontal_kd_n_m_s_per_rad if hip else cfg.trunk_kd_n_m_s_per_rad if trunk
                  else cfg.arm_kd_n_m_s_per_rad)  # fmt: skip
            act = self._act[names.motor(j) if hip else names.servo(j)]
            jnt = model.joint(j)
            self._pd.append((act, jnt.qposadr[0], jnt.dofadr[0], kp, kd))

    def reset(self, model: mujoco.MjModel, data: mujoco.MjData, rng: np.random.Generator) -> None:
        """Standing reference (the ``lqr_stand`` posture), the clock at ``start_s``."""
        self.q_stand = upright_qpos(model, self.params.standing_pelvis_height_m, 0.0, 5.0, 10.0)
        self._y0 = float(data.qpos[1])
        self._yaw0 = float(_pelvis_angles(data.qpos[3:7])[2])
        self._t0 = float(data.time)

    def reference(self, model: mujoco.MjModel, t: float) -> dict[str, tuple[float, float]]:
        """``{joint: (angle, rate)}`` of the table-driven joints at time ``t`` (rad, rad/s)."""
        c = self.cfg
        tc = max(t - self._t0 - c.start_s, 0.0)
        ramp_t = c.ramp_cycles * c.period_s
        a = _smoothstep(tc / ramp_t) if ramp_t > 0 else 1.0
        da = 0.0
        if 0.0 < tc < ramp_t:
            x = tc / ramp_t
            da = 6.0 * x * (1.0 - x) / ramp_t
        out = {}
        for s, traj in (("r", self.right), ("l", self.left)):
            q, v, _ = traj.evaluate(tc + c.start_phase * c.period_s)
            for col, k in self._cols.items():
                j = names.sided(GAIT_COLUMNS[col], s)
                q0 = float(self.q_stand[model.joint(j).qposadr[0]])
                out[j] = (q0 + a * (q[k] - q0), a * v[k] + da * (q[k] - q0))
        return out

    def __call__(self, model: mujoco.MjModel, data: mujoco.MjData) -> np.ndarray:
        c = self.cfg
        u = np.zeros(model.nu)
        ref = self.reference(model, float(data.time))
        fn = self._reader.normal_forces(data)[self._feet]
        share = fn / fn.sum() if fn.sum() > 1.0 else np.zeros(2)
        ang = _pelvis_angles(data.qpos[3:7])
        om = data.qvel[3:6]
        for k, s in enumerate(names.SIDES):
            for base, kp, kd in (
                ("hip_flexion", c.hip_kp_n_m_per_rad, c.hip_kd_n_m_s_per_rad),
                ("knee_angle", c.knee_kp_n_m_per_rad, c.knee_kd_n_m_s_per_rad),
            ):
                j = names.sided(base, s)
                jnt = model.joint(j)
                q, v = data.qpos[jnt.qposadr[0]], data.qvel[jnt.dofadr[0]]
                qr, vr = ref[j]
                tau = kp * (qr - q) + kd * (vr - v)
                if c.gravity_ff:
                    tau += data.qfrc_bias[jnt.dofadr[0]]
                if base == "hip_flexion":
                    # hip flexion torque tilts the pelvis forward (+pitch): extend against it
                    tau -= share[k] * (
                        c.pelvis_kp_n_m_per_rad * ang[1] + c.pelvis_kd_n_m_s_per_rad * om[1]
                    )
                u[self._act[names.motor(j)]] = tau
        for act, qa, da, kp, kd in self._pd:
            j = model.joint(model.actuator_trnid[act, 0]).name
            qr, vr = ref.get(j, (float(self.q_stand[qa]), 0.0))
            u[act] = kp * (qr - data.qpos[qa]) + kd * (vr - data.qvel[da])
        for k, s in enumerate(names.SIDES):
            # stance hip adduction holds the pelvis roll; its torque on the pelvis about +x
            # is -tau on the right (axis ~ +x) and +tau on the left (axis ~ -x)
            j = names.sided("hip_adduction", s)
            sign = 1.0 if s == "r" else -1.0
            corr = c.pelvis_kp_n_m_per_rad * ang[0] + c.pelvis_kd_n_m_s_per_rad * om[0]
            u[self._act[names.motor(j)]] += sign * share[k] * corr
        if self.has_aids:
            u[self._act[names.HARNESS]] = self.harness_n
            u[self._act[names.stabiliser("y")]] = (
                -c.stab_lateral_kp_n_per_m * (data.qpos[1] - self._y0)
                - c.stab_lateral_kd_n_s_per_m * data.qvel[1]
            )
            target = np.array([0.0, 0.0, self._yaw0])
            for i, axis in enumerate(("roll", "pitch", "yaw")):
                u[self._act[names.stabiliser(axis)]] = (
                    -c.stab_rot_kp_n_m_per_rad * (ang[i] - target[i])
                    - c.stab_rot_kd_n_m_s_per_rad * om[i]
                )
        return np.clip(u, self._lim[:, 0], self._lim[:, 1])


def make_assisted_walk(
    cfg: AssistedWalkConfig, params: HumanParams, variant: str, model: mujoco.MjModel
) -> AssistedWalk:
    """``ControllerEntry.make`` of :class:`AssistedWalk`."""
    return AssistedWalk(cfg, params, model)


# --- metrics ---------------------------------------------------------------------------------
def count_steps(
    time: np.ndarray,
    normal_force_n: dict[str, np.ndarray],
    on_n: float,
    off_n: float,
    until_s: float = math.inf,
    min_swing_s: float = 0.0,
) -> list[tuple[float, str]]:
    """Consecutive steps: foot touchdowns (``stance_from_force`` with hysteresis, then
    ``stance_events``) before ``until_s``, in time order, each after a swing of at least
    ``min_swing_s``, keeping only touchdowns of the other foot than the last counted one
    (a re-contact of the same foot, or a scuff of the swing foot, is not a step).

    Returns:
        ``[(touchdown_s, side), ...]``.
    """
    events = []
    for side, f in normal_force_n.items():
        lift = -math.inf
        for e in stance_events(time, stance_from_force(f, on_n, off_n)):
            td = e["touchdown_s"]
            if np.isfinite(td) and td < until_s and td - lift >= min_swing_s:
                events.append((td, side))
            lift = e["lift_off_s"]
    out: list[tuple[float, str]] = []
    for t, side in sorted(events):
        if not out or out[-1][1] != side:
            out.append((t, side))
    return out


def fall_time(run: RunData) -> float:
    """First time the pelvis is below ``FALL_HEIGHT_FRACTION`` of standing height or a
    non-foot segment touches the ground; inf when balance is kept."""
    z = run.signal("pelvis_pos_m")[:, 2]
    bad = z < FALL_HEIGHT_FRACTION * run.params.standing_pelvis_height_m
    for g in (names.BODY_GROUP, *(names.hand_group(s) for s in names.SIDES)):
        bad |= run.signal(f"grf_normal_{g}_n") > 0.0
    i = np.flatnonzero(bad)
    return float(run.time[i[0]]) if len(i) else math.inf


def _power_stats(run: RunData, act: int, dof: int, mass: float, dt: np.ndarray) -> dict:
    f = run.arrays["actuator_force"][:, act]
    v = run.arrays["qvel"][:, dof]
    p = f * v
    return {
        "peak_torque_n_m": float(np.abs(f).max()),
        "peak_torque_n_m_per_kg": float(np.abs(f).max() / mass),
        "peak_power_w": float(np.abs(p).max()),
        "positive_work_j": float(np.sum(np.clip(p[:-1], 0, None) * dt)),
        "net_work_j": float(np.sum(p[:-1] * dt)),
    }


def walk_metrics(run: RunData) -> dict[str, Any]:
    """Steps, speed, balance, orthosis torques/power, GRF, COP, ZMP, aids' forces and work."""
    m = run.model
    t = run.time
    dt = np.diff(t)
    mass = float(m.body_subtreemass[1])
    w = mass * float(np.linalg.norm(m.opt.gravity))
    groups = contact_groups(run.params, "")
    fn = {s: run.signal(f"grf_normal_{names.foot_group(s)}_n") for s in names.SIDES}
    t_fall = fall_time(run)
    steps = count_steps(t, fn, groups.stance_on_n, groups.stance_off_n, t_fall, MIN_SWING_S)
    end = min(t_fall, float(t[-1]))
    upto = t <= end
    x = run.signal("pelvis_pos_m")[:, 0]
    z = run.signal("pelvis_pos_m")[:, 2]
    i_end = int(np.flatnonzero(upto)[-1])
    walk_t0 = steps[0][0] if steps else float(t[0])
    i0 = int(np.searchsorted(t, walk_t0))
    other = [names.BODY_GROUP] + [names.hand_group(s) for s in names.SIDES]
    orth = {}
    for s in names.SIDES:
        for j in names.orthosis_joints(s):
            orth[j] = _power_stats(run, m.actuator(names.motor(j)).id, m.joint(j).dofadr[0],
                                   mass, dt)  # fmt: skip
    peak = {
        base: max(orth[names.sided(base, s)]["peak_torque_n_m_per_kg"] for s in names.SIDES)
        for base in ("hip_flexion", "knee_angle")
    }
    grf = {}
    for s in names.SIDES:
        g = names.foot_group(s)
        cop = run.signal(f"cop_{g}_m")
        ankle_x = run.signal("ankle_pos_m")[:, 0 if s == "r" else 1, 0]
        on = np.isfinite(cop[:, 0]) & upto
        grf[g] = {
            "normal_peak_over_weight": float(fn[s][upto].max() / w),
            "normal_mean_over_weight": float(fn[s][upto].mean() / w),
            "cop_minus_ankle_x_min_m": float((cop[on, 0] - ankle_x[on]).min())
            if on.any()
            else math.nan,  # fmt: skip
            "cop_minus_ankle_x_max_m": float((cop[on, 0] - ankle_x[on]).max())
            if on.any()
            else math.nan,  # fmt: skip
        }
    zmp = run.signal("zmp_m")
    com_x = run.signal("com_m")[:, 0]
    zon = np.isfinite(zmp[:, 0]) & upto
    out: dict[str, Any] = {
        "duration_s": float(t[-1] - t[0]),
        "body_weight_n": w,
        "steps": len(steps),
        "step_touchdowns_s": [round(a, 4) for a, _ in steps],
        "fall_time_s": t_fall if math.isfinite(t_fall) else None,
        "balance_kept": bool(not math.isfinite(t_fall)),
        "mean_speed_m_s": float((x[i_end] - x[0]) / max(t[i_end] - t[0], 1e-9)),
        "walking_speed_from_first_step_m_s": float(
            (x[i_end] - x[i0]) / max(t[i_end] - t[i0], 1e-9)
        ),
        "distance_m": float(x[i_end] - x[0]),
        "pelvis_height_min_over_standing": float(z.min() / run.params.standing_pelvis_height_m),
        "non_foot_ground_force_max_n": max(
            float(np.abs(run.signal(f"grf_normal_{g}_n")).max()) for g in other
        ),
        "peak_hip_torque_n_m_per_kg": peak["hip_flexion"],
        "peak_knee_torque_n_m_per_kg": peak["knee_angle"],
        "orthosis": orth,
        "grf": grf,
        "zmp_minus_com_x_abs_max_m": float(np.abs(zmp[zon, 0] - com_x[zon]).max())
        if zon.any()
        else math.nan,
    }
    if names.HARNESS in {m.actuator(i).name for i in range(m.nu)}:
        aid = {}
        for name, (dof, field) in WALK_AID_DOFS.items():
            st = _power_stats(run, m.actuator(name).id, dof, mass, dt)
            st["limit"] = float(getattr(run.params, field))
            aid[name] = st
        h = run.arrays["actuator_force"][:, m.actuator(names.HARNESS).id]
        out["harness_force_mean_over_weight"] = float(h.mean() / w)
        out["aids"] = aid
    return out


def ankle_signal(model: mujoco.MjModel, params: HumanParams, variant: str) -> dict:
    """``ankle_pos_m``: both foot-body origins (the ankles), ``(2, 3)``."""
    ids = [model.body(names.body("foot", s)).id for s in names.SIDES]
    return {"ankle_pos_m": lambda m, d: d.xpos[ids].copy()}


def _is_assisted(cfg: Any) -> bool:
    return cfg.controller_name == "assisted_walk" and cfg.params.walk_aids


def _is_free(cfg: Any) -> bool:
    return cfg.controller_name == "assisted_walk" and not cfg.params.walk_aids


def _walk_checks(applies, kind: str, tag: str) -> tuple[PaperCheck, ...]:
    return (
        PaperCheck(
            name=f"{tag}_steps",
            source="(choice) at least 10 consecutive steps before any fall",
            description="alternating foot touchdowns before the first fall",
            unit="-",
            paper_value=float(MIN_STEPS),
            tolerance=0.0,
            tolerance_kind="abs",
            comparison="at_least",
            metric="steps",
            kind=kind,
            applies=applies,
        ),
        PaperCheck(
            name=f"{tag}_mean_speed",
            source="(choice) powered-exoskeleton speeds are 0.2-0.5 m/s",
            description="pelvis forward displacement / time, from the start to the end or fall",
            unit="m/s",
            paper_value=MIN_SPEED_M_S,
            tolerance=0.0,
            tolerance_kind="abs",
            comparison="at_least",
            metric="mean_speed_m_s",
            kind=kind,
            applies=applies,
        ),
        PaperCheck(
            name=f"{tag}_pelvis_height",
            source="(choice) balance kept: pelvis above 0.8 of standing height",
            description="lowest pelvis height / standing pelvis height",
            unit="-",
            paper_value=FALL_HEIGHT_FRACTION,
            tolerance=0.0,
            tolerance_kind="abs",
            comparison="at_least",
            metric="pelvis_height_min_over_standing",
            kind=kind,
            applies=applies,
        ),
        PaperCheck(
            name=f"{tag}_only_feet_touch",
            source="(choice) balance kept: no body but the feet touches the ground",
            description="largest ground normal force on the hands or any other segment",
            unit="N",
            paper_value=0.0,
            tolerance=0.0,
            tolerance_kind="abs",
            comparison="at_most",
            metric="non_foot_ground_force_max_n",
            kind=kind,
            applies=applies,
        ),
    )


WALK_CHECKS = _walk_checks(_is_assisted, "gate", "walk") + _walk_checks(
    _is_free, "report", "walk_free"
)
