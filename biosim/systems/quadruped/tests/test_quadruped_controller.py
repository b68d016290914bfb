"""The bounding controller's fast step against its plain per-leg formulation ([cleg] Sec. 2.1).

:class:`BoundingController` is written for speed (views, psi from the C axis, inlined laws).
:class:`_Reference` below is the same controller written plainly, leg by leg, with the
library functions (:func:`kinematics.contact_psi`, :func:`kinematics.slide_stiffness_factor`,
:func:`params.motor_torque_limits`, :class:`ContactReader`). Driving the bound with the fast
one and calling both at every control period, every phase switch and contact must be the
same and every ctrl and telemetry value the same to float rounding, and the motor
force MuJoCo applies at each control instant must be the torque clipped to the motor line.
"""

from __future__ import annotations

import math
from pathlib import Path

import mujoco
import numpy as np
import pytest

from biosim.config import load_config
from biosim.core.contact import ContactReader
from biosim.runner import build_model, prepare
from biosim.systems.quadruped import kinematics, names
from biosim.systems.quadruped.builder import contact_groups
from biosim.systems.quadruped.builder import legs as model_legs
from biosim.systems.quadruped.controllers import BoundConfig, BoundingController, Phase
from biosim.systems.quadruped.params import QuadrupedParams, motor_torque_limits

CONFIGS = Path(__file__).resolve().parents[4] / "configs"
RUNS = {"planar": "quadruped_bound.yaml", "spatial": "quadruped_bound_spatial.yaml"}
# The fast step reads psi from the C's axis, the plain one from its sites (kinematics.
# contact_psi): the same angle up to float rounding (1e-12 rad); what depends on it agrees to
# 1e-9 (relative, or absolute where the published law passes through 0 steeply); phases and
# contacts must be equal.
PSI_TOL = 1e-12
TOL = 1e-9
_STANCE_OF = {Phase.BACK_STANCE: 0, Phase.FRONT_STANCE: 1}
_RETRACTED = {
    Phase.BACK_STANCE: 1,
    Phase.FLIGHT_AFTER_BACK: 0,
    Phase.FRONT_STANCE: 0,
    Phase.FLIGHT_AFTER_FRONT: 1,
}


class _Reference:
    """The bound written leg by leg (the controller's formulation before it was optimised)."""

    def __init__(self, cfg: BoundConfig, p: QuadrupedParams, variant: str, model: mujoco.MjModel):
        self.cfg, self.p = cfg, p
        self.legs = model_legs(variant)
        self.group = np.array([0 if names.GROUP_OF[leg] == "back" else 1 for leg in self.legs])
        self.normal, self.tangent = kinematics.slope_frame(p.incline_rad)
        jnt = model.joint
        self.hip_q = [jnt(names.hip(g)).qposadr[0] for g in self.legs]
        self.hip_v = [jnt(names.hip(g)).dofadr[0] for g in self.legs]
        self.knee_q = [jnt(names.knee(g)).qposadr[0] for g in self.legs]
        self.knee_v = [jnt(names.knee(g)).dofadr[0] for g in self.legs]
        self.s_v = [jnt(names.chord_slide(g)).dofadr[0] for g in self.legs]
        self.rim = [model.site(names.rim_site(g)).id for g in self.legs]
        self.centre = [model.site(names.centre_site(g)).id for g in self.legs]
        self.a_hip = [model.actuator(names.hip_motor(g)).id for g in self.legs]
        self.a_knee = [model.actuator(names.knee_motor(g)).id for g in self.legs]
        self.a_k = [model.actuator(names.stiffness_actuator(g)).id for g in self.legs]
        self.reader = ContactReader(model, contact_groups(p, variant))
        self.trunk = model.body(names.TRUNK).id
        self.group_legs = [np.flatnonzero(self.group == g) for g in (0, 1)]
        self.phase = Phase.FLIGHT_AFTER_FRONT
        self.phase_start = 0.0
        self.no_contact = np.zeros(2, dtype=int)
        self.stance_time = np.full(2, cfg.stance_time_init_s)
        self.touchdown = np.zeros(2)
        self.ctrl = np.zeros(model.nu)
        self.torque = np.zeros(model.nu)  # hip/knee torques after the line, per actuator

    def __call__(self, model: mujoco.MjModel, data: mujoco.MjData) -> dict[str, np.ndarray]:
        cfg, p = self.cfg, self.p
        n = len(self.legs)
        contact = np.zeros(2, dtype=bool)
        contact[self.group[self.reader.in_contact(data)[:n]]] = True
        rot = data.xmat[self.trunk].reshape(3, 3)
        theta = math.atan2(rot[2, 0], rot[0, 0]) - p.incline_rad
        rate = -float(data.cvel[self.trunk][1])
        vel = np.zeros(6)
        mujoco.mj_objectVelocity(model, data, mujoco.mjtObj.mjOBJ_BODY, self.trunk, vel, 0)
        v = float(vel[3:] @ self.tangent)
        psi = [
            kinematics.contact_psi(
                data.site_xpos[self.rim[i]],
                data.site_xpos[self.centre[i]],
                p.c_leg_radius_m,
                self.normal,
                self.tangent,
            )
            for i in range(n)
        ]
        # phase switches
        stance = _STANCE_OF.get(self.phase)
        new = None
        if stance is not None:
            self.no_contact[stance] = 0 if contact[stance] else self.no_contact[stance] + 1
            psi_pair = sum(psi[j] for j in self.group_legs[stance]) / len(self.group_legs[stance])
            if self.no_contact[stance] >= cfg.debounce_steps or psi_pair >= cfg.lift_off_psi_rad:
                new = Phase(self.phase + 1)
                self.stance_time[stance] = float(data.time) - self.phase_start
        else:
            lands = 1 if self.phase == Phase.FLIGHT_AFTER_BACK else 0
            if contact[lands]:
                new = Phase((self.phase + 1) % 4)
                self.no_contact[lands] = 0
        if new is not None:
            self.phase = new
            self.phase_start = float(data.time)
        stance = _STANCE_OF.get(self.phase)
        retracted = _RETRACTED[self.phase]
        sw = cfg.swing
        t_s = (float(self.stance_time[0]) + float(self.stance_time[1])) / 2.0
        x_f = v * t_s / 2.0 + cfg.speed_gain_s * (v - cfg.target_speed_m_per_s)
        sin_phi = (x_f - p.c_leg_radius_m * math.sin(sw.touchdown_c_angle_rad)) / p.link1_length_m
        phi_td = math.asin(max(-1.0, min(1.0, sin_phi)))
        phi_td = max(-cfg.max_touchdown_angle_rad, min(cfg.max_touchdown_angle_rad, phi_td))
        app_all, k_all = np.zeros(n), np.zeros(n)
        for i in range(n):
            g = self.group[i]
            hq, hv = data.qpos[self.hip_q[i]], float(data.qvel[self.hip_v[i]])
            kq, kv = data.qpos[self.knee_q[i]], float(data.qvel[self.knee_v[i]])
            if stance is not None and g == stance:
                gains = cfg.back if g == 0 else cfg.front
                thrust = gains.hip_thrust_n_m
                thrust += gains.hip_thrust_per_speed_n_m_s_per_m * max(
                    0.0, cfg.target_speed_m_per_s - v
                )
                tau_hip = -thrust + gains.pitch_kp_n_m_per_rad * (theta - gains.pitch_ref_rad)
                tau_hip += gains.pitch_kd_n_m_s_per_rad * rate
                knee_ref = gains.extend_c_angle_rad - (theta + hq)
                tau_knee = gains.knee_kp_n_m_per_rad * (knee_ref - kq)
                tau_knee -= gains.knee_kd_n_m_s_per_rad * kv
                s_dot = data.qvel[self.s_v[i]]
                app = gains.appendage_compression if s_dot >= 0 else gains.appendage_extension
            else:
                self.touchdown[g] = phi_td
                hip_ref = phi_td - theta
                c_ref = sw.retract_c_angle_rad if g == retracted else sw.touchdown_c_angle_rad
                knee_ref = c_ref - (theta + hip_ref)
                tau_hip = sw.hip_kp_n_m_per_rad * (hip_ref - hq) - sw.hip_kd_n_m_s_per_rad * hv
                tau_knee = sw.knee_kp_n_m_per_rad * (knee_ref - kq)
                tau_knee -= sw.knee_kd_n_m_s_per_rad * kv
                app = sw.appendage
            app = min(max(app, p.appendage_min), p.appendage_max)
            app_all[i] = app
            k_all[i] = kinematics.effective_stiffness(p, psi[i], app)
            self.ctrl[self.a_k[i]] = kinematics.slide_stiffness_factor(p, psi[i], app)
            for a, tau, ts, w in (
                (self.a_hip[i], tau_hip, p.hip_torque_max_n_m, hv),
                (self.a_knee[i], tau_knee, p.knee_torque_max_n_m, kv),
            ):
                lo, hi = motor_torque_limits(p, ts, w)
                self.torque[a] = min(max(tau, lo), hi)
                if p.motor_model == "ideal":
                    self.ctrl[a] = min(max(tau, -ts), ts)
                else:  # the drive voltage over the bus voltage (builder._add_motor)
                    w0 = p.joint_no_load_speed_rad_per_s
                    self.ctrl[a] = min(max(tau / ts + w / w0, -1.0), 1.0)
        return {
            "phase": np.array(float(self.phase)),
            "psi_rad": np.array(psi),
            "appendage": app_all,
            "k_eff_n_per_m": k_all,
            "touchdown_angle_rad": self.touchdown.copy(),
            "foot_contact": contact.astype(float),
            "speed_m_per_s": np.array(v),
        }


@pytest.mark.slow
@pytest.mark.parametrize(
    ("variant", "sets"),
    [
        ("planar", []),
        ("spatial", []),
        ("planar", ["params.motor_model=ideal"]),
        ("planar", ["params.stiffness_law=as_published", "params.incline_rad=0.0"]),
    ],
)
def test_fast_step_equals_the_plain_formulation(variant: str, sets: list[str]) -> None:
    """3 s of the bound: the same phases, ctrl and telemetry at every control step; the motor
    force applied at each control instant is the torque on the motor line."""
    import warnings

    with warnings.catch_warnings():
        warnings.simplefilter("ignore", UserWarning)  # the published law's warning
        cfg = load_config(CONFIGS / RUNS[variant], [*sets, "sim.duration_s=3.0"])
        _, model = build_model(cfg)
        data, fast, _ = prepare(cfg, model)
    assert isinstance(fast, BoundingController)
    ref = _Reference(cfg.controller, cfg.params, cfg.variant, model)
    ref.phase_start = float(data.time)
    motors = ref.a_hip + ref.a_knee
    phases = set()
    for _ in range(cfg.sim.n_control_steps):
        ctrl = fast(model, data).copy()
        want = ref(model, data)
        np.testing.assert_allclose(ctrl, ref.ctrl, rtol=0, atol=TOL)
        got = fast.telemetry()
        assert list(got) == list(want)
        for k, v in want.items():
            if k in ("phase", "foot_contact"):
                np.testing.assert_array_equal(got[k], v, err_msg=k)
            elif k == "psi_rad":
                np.testing.assert_allclose(got[k], v, rtol=0, atol=PSI_TOL, err_msg=k)
            else:
                np.testing.assert_allclose(got[k], v, rtol=TOL, atol=TOL, err_msg=k)
        phases.add(int(want["phase"]))
        data.ctrl[:] = ctrl
        mujoco.mj_forward(model, data)  # forces at this instant (mj_step recomputes them)
        np.testing.assert_allclose(data.actuator_force[motors], ref.torque[motors], atol=1e-9)
        mujoco.mj_step(model, data, cfg.sim.n_substeps)
    assert phases == {0, 1, 2, 3}
