"""The four-phase bounding controller of [cleg] Sec. 2.1 / 3.3, closed-loop.

Phases ([cleg] Fig. 2.1): back stance -> flight -> front stance -> flight. Switches come from
contact and leg state, never from a clock:

* stance -> flight when the stance pair has lost ground contact for ``debounce_steps`` control
  steps (or its psi passes ``lift_off_psi_rad``, the Table 2 sweep end, which forces lift-off);
* flight -> next stance at the touchdown of the other pair.

Per leg role (every torque clipped to the per-leg motor model of the params: stall torques
hip 80 and knee 100 N m, sized in :class:`QuadrupedParams`, on the torque-speed line of
:func:`params.motor_torque_limits`, 40 rad/s no-load speed at the joint by default):

* stance: the hip servoes body pitch (the stance hip is the only pitch actuator, as in
  Raibert's bound) and adds a backward-sweep thrust that grows with the speed deficit; the
  knee turns the C back to its stance angle: the C is a cam pivoted on its rim, so this extends
  the leg and rolls it forward (the thesis's C-link torque "to propel"); the chord spring's
  appendage is low while the chord compresses and high while it extends, so each stance
  returns more energy than the landing stored (the variable stiffness put to work);
* in the air: link 1 of both pairs goes to the placement angle of the forward-speed regulator,
  x_f = v T_s / 2 + k_v (v - v_des) (Raibert foot placement, x_f the foot ahead of the hip
  along the slope); the pair that lands next sets its C to ``touchdown_c_angle_rad``, the pair
  that just lifted off turns it to ``retract_c_angle_rad`` so that it clears the ground.

The chord spring force -k_eff(psi) * appendage * compression is written every step through the
``c_leg_stiffness_*`` actuators (ctrl = appendage * factor(psi) * cos^2 psi, see
:func:`kinematics.slide_stiffness_factor`).
"""

from __future__ import annotations

import enum
import math

import mujoco
import numpy as np

from biosim.core.contact import ContactReader
from biosim.core.schema import bounded, bounded_int, params_dataclass
from biosim.systems.quadruped import kinematics, names
from biosim.systems.quadruped.builder import contact_groups
from biosim.systems.quadruped.builder import legs as model_legs
from biosim.systems.quadruped.params import (
    PSI_RANGE_RAD,
    Angle,
    Factor,
    QuadrupedParams,
    motor_torque_limits,
)

Gain = bounded(0.0, 1e6)  # N m/rad, N m s/rad, N m s/m per physical leg


class Phase(enum.IntEnum):
    """Bounding phases in their [cleg] Sec. 2.1 order."""

    BACK_STANCE = 0
    FLIGHT_AFTER_BACK = 1
    FRONT_STANCE = 2
    FLIGHT_AFTER_FRONT = 3


@params_dataclass
class StanceGains:
    """Gains of one pair while it is in stance (torques per physical leg).

    Attributes:
        pitch_ref_rad: body pitch relative to the slope that the stance hip servoes toward.
        pitch_kp_n_m_per_rad, pitch_kd_n_m_s_per_rad: hip PD of body pitch (Raibert's stance
            attitude servo; the stance hip is the only pitch actuator).
        hip_thrust_n_m: feed-forward hip torque sweeping the leg backward (clockwise).
        hip_thrust_per_speed_n_m_s_per_m: extra sweep torque per m/s of speed deficit.
        knee_kp_n_m_per_rad, knee_kd_n_m_s_per_rad: knee PD that turns the C back to
            ``extend_c_angle_rad`` (its angle to the slope normal): the C is a cam pivoted on
            its rim, so this extends the leg and rolls it forward, the thesis's C-link thrust.
        extend_c_angle_rad: C angle the stance knee drives to (0: knee above the contact).
        appendage_compression, appendage_extension: appendage factor while the chord
            compresses / extends (higher on the way out injects energy).
    """

    pitch_ref_rad: Angle = 0.0
    pitch_kp_n_m_per_rad: Gain = 10.2
    pitch_kd_n_m_s_per_rad: Gain = 2.1
    hip_thrust_n_m: bounded(-1e4, 1e4) = 10.85
    hip_thrust_per_speed_n_m_s_per_m: Gain = 10.1
    knee_kp_n_m_per_rad: Gain = 59.0
    knee_kd_n_m_s_per_rad: Gain = 2.0
    extend_c_angle_rad: Angle = -0.06
    appendage_compression: Factor = 1.0
    appendage_extension: Factor = 1.88


@params_dataclass
class SwingGains:
    """PD gains of the legs in the air ([C]: Kp 100, Kd 2), per physical leg.

    Attributes:
        hip_kp_n_m_per_rad, hip_kd_n_m_s_per_rad, knee_kp_n_m_per_rad, knee_kd_n_m_s_per_rad.
        touchdown_c_angle_rad: C angle to the slope normal of the landing pair (+: foot ahead
            of the knee, so the stance knee has a stroke to extend through). The chord is an
            inscribed angle, so a C angle a lands at psi ~ -a / 2 (shifted by the body and link
            angles at landing): 1.37 rad lands at psi -0.61 (front) / -0.70 (back), toward the
            thesis's -0.8722 (Table 2), where 0.89 rad landed at -0.44 / -0.57; the longer cam
            stroke (1.37 -> -0.06 rad of C rotation) lengthens the stance from ~0.05 to ~0.07 s
            and the psi sweep from 0.14 to 0.27 rad (README).
        retract_c_angle_rad: C angle of the pair that just lifted off (shortens the leg by
            r (1 - cos)); kept above the touchdown angle so that the leg swinging forward
            clears the slope while the other pair is in stance, and turns down to its
            touchdown angle only in the flight before its own landing.
        appendage: appendage factor in the air.
    """

    hip_kp_n_m_per_rad: Gain = 100.0
    hip_kd_n_m_s_per_rad: Gain = 2.0
    knee_kp_n_m_per_rad: Gain = 100.0
    knee_kd_n_m_s_per_rad: Gain = 2.0
    touchdown_c_angle_rad: Angle = 1.37
    retract_c_angle_rad: Angle = 1.51
    appendage: Factor = 1.0


@params_dataclass
class BoundConfig:
    """The bounding state machine.

    Attributes:
        target_speed_m_per_s: v_des along the slope.
        speed_gain_s: k_v of the foot placement x_f = v T_s / 2 + k_v (v - v_des) (m per m/s).
        lift_off_psi_rad: a stance ends when its psi passes this ([cleg] Table 2 sweep end).
        max_touchdown_angle_rad: bound of link 1's placement angle to the slope normal.
        stance_time_init_s: T_s of the placement before a stance has been measured.
        debounce_steps: control steps without contact that end a stance.
        back, front: stance gains of the two pairs.
        swing: gains in the air.

    Defaults: the touchdown C angle and the knee limit were set from the cam geometry and the
    motor sizing (SwingGains, QuadrupedParams); the rest were then picked by bounded random
    searches over 10 s runs, ranked by the *worst* distance under +-5 % perturbations of the
    gains, not by the nominal distance (README "Robustness"). v_des = 2.04 m/s sits above the
    ~1.5-1.7 m/s the bound settles to, so the placement keeps asking for a little more speed;
    the achieved speed is set by the thrust the stance knee and hip can deliver.
    """

    target_speed_m_per_s: bounded(-100.0, 100.0) = 2.04
    speed_gain_s: bounded(0.0, 100.0) = 0.052
    lift_off_psi_rad: bounded(1e-3, math.pi) = PSI_RANGE_RAD
    max_touchdown_angle_rad: bounded(1e-3, math.pi) = 0.6
    stance_time_init_s: bounded(1e-3, 10.0) = 0.15
    debounce_steps: bounded_int(1, 10_000) = 3
    back: StanceGains = StanceGains()
    front: StanceGains = StanceGains(
        pitch_kp_n_m_per_rad=12.7, knee_kp_n_m_per_rad=58.0, extend_c_angle_rad=-0.08
    )
    swing: SwingGains = SwingGains()


_STANCE_OF = {Phase.BACK_STANCE: 0, Phase.FRONT_STANCE: 1}
# (landing group, retracted group) per phase; group 0 = back, 1 = front.
_SWING_ROLES = {
    Phase.BACK_STANCE: (None, 1),
    Phase.FLIGHT_AFTER_BACK: (1, 0),
    Phase.FRONT_STANCE: (None, 0),
    Phase.FLIGHT_AFTER_FRONT: (0, 1),
}


class BoundingController:
    """Four-phase bound with contact-driven switches and foot-placement speed control.

    ctrl layout: per leg (builder order) hip, knee motors, then the chord springs. The same
    commands go to both legs of a spatial pair.
    """

    def __init__(
        self, cfg: BoundConfig, params: QuadrupedParams, variant: str, model: mujoco.MjModel
    ):
        self.cfg = cfg
        self.params = params
        self.variant = variant
        self.legs = model_legs(variant)
        self.group = np.array([0 if names.GROUP_OF[leg] == "back" else 1 for leg in self.legs])
        p = params
        self.normal, self.tangent = kinematics.slope_frame(p.incline_rad)
        self._hip_q = np.array([model.joint(names.hip(g)).qposadr[0] for g in self.legs])
        self._hip_v = np.array([model.joint(names.hip(g)).dofadr[0] for g in self.legs])
        self._knee_q = np.array([model.joint(names.knee(g)).qposadr[0] for g in self.legs])
        self._knee_v = np.array([model.joint(names.knee(g)).dofadr[0] for g in self.legs])
        self._s_q = np.array([model.joint(names.chord_slide(g)).qposadr[0] for g in self.legs])
        self._s_v = np.array([model.joint(names.chord_slide(g)).dofadr[0] for g in self.legs])
        self._rim = np.array([model.site(names.rim_site(g)).id for g in self.legs])
        self._centre = np.array([model.site(names.centre_site(g)).id for g in self.legs])
        act = lambda n: model.actuator(n).id  # noqa: E731
        self._a_hip = np.array([act(names.hip_motor(g)) for g in self.legs])
        self._a_knee = np.array([act(names.knee_motor(g)) for g in self.legs])
        self._a_k = np.array([act(names.stiffness_actuator(g)) for g in self.legs])
        # Contact groups: one per leg (rows 0..n_legs-1, builder order), then the body.
        self._contact_reader = ContactReader(model, contact_groups(p, variant))
        self._n_legs = len(self.legs)
        self._trunk = model.body(names.TRUNK).id
        self._lever = p.link1_length_m + p.c_leg_radius_m  # hip to C centre at knee = 0
        self._hip_max = p.hip_torque_max_n_m
        self._knee_max = p.knee_torque_max_n_m
        self._group_legs = [np.flatnonzero(self.group == g) for g in (0, 1)]
        self._vel6 = np.zeros(6)

    def reset(self, model: mujoco.MjModel, data: mujoco.MjData, rng: np.random.Generator) -> None:
        self._ctrl = np.zeros(model.nu)
        self.phase = Phase.FLIGHT_AFTER_FRONT
        self._phase_start = float(data.time)
        self._no_contact = np.zeros(2, dtype=int)
        self._stance_time = np.full(2, self.cfg.stance_time_init_s)
        self._psi = np.zeros(len(self.legs))
        self._appendage = np.ones(len(self.legs))
        self._k_eff = np.zeros(len(self.legs))
        self._touchdown_angle = np.zeros(2)
        self._contact = np.zeros(2, dtype=bool)
        self._speed = 0.0

    # -- observation -------------------------------------------------------------------
    def _contacts(self, data: mujoco.MjData) -> np.ndarray:
        """Ground contact per leg pair (back, front): any leg of the pair touches the floor."""
        out = np.zeros(2, dtype=bool)
        if data.ncon == 0:
            return out
        leg_contact = self._contact_reader.in_contact(data)[: self._n_legs]
        out[self.group[leg_contact]] = True
        return out

    def _body_state(self, model: mujoco.MjModel, data: mujoco.MjData) -> tuple[float, float, float]:
        """(pitch relative to the slope, pitch rate, speed along the slope)."""
        R = data.xmat[self._trunk].reshape(3, 3)
        pitch_abs = math.atan2(R[2, 0], R[0, 0])
        # world angular velocity about -y of the trunk (cvel is (rot, lin) at the subtree COM)
        rate = -float(data.cvel[self._trunk][1])
        vel = self._vel6
        mujoco.mj_objectVelocity(model, data, mujoco.mjtObj.mjOBJ_BODY, self._trunk, vel, 0)
        v = float(vel[3:] @ self.tangent)
        return pitch_abs - self.params.incline_rad, rate, v

    def __call__(self, model: mujoco.MjModel, data: mujoco.MjData) -> np.ndarray:
        cfg, p = self.cfg, self.params
        contact = self._contacts(data)
        self._contact = contact
        theta, theta_rate, v = self._body_state(model, data)
        self._speed = v
        for i in range(len(self.legs)):
            self._psi[i] = kinematics.contact_psi(
                data.site_xpos[self._rim[i]],
                data.site_xpos[self._centre[i]],
                p.c_leg_radius_m,
                self.normal,
                self.tangent,
            )
        psi = self._psi.tolist()  # plain floats: np.mean on 1-2 elements costs more than the math
        psi_group = np.array([sum(psi[j] for j in idx) / len(idx) for idx in self._group_legs])
        self._update_phase(data, contact, psi_group)

        stance = _STANCE_OF.get(self.phase)
        _, retracted = _SWING_ROLES[self.phase]
        sw = cfg.swing
        hip_q, hip_v = data.qpos[self._hip_q], data.qvel[self._hip_v]
        knee_q, knee_v = data.qpos[self._knee_q], data.qvel[self._knee_v]
        s_v = data.qvel[self._s_v]
        # Raibert foot placement: foot x_f ahead of the hip along the slope at touchdown.
        t_s = (float(self._stance_time[0]) + float(self._stance_time[1])) / 2.0
        x_f = v * t_s / 2.0 + cfg.speed_gain_s * (v - cfg.target_speed_m_per_s)
        r, l1 = p.c_leg_radius_m, p.link1_length_m
        alpha_td = sw.touchdown_c_angle_rad
        sin_phi = (x_f - r * math.sin(alpha_td)) / l1
        phi_td = math.asin(max(-1.0, min(1.0, sin_phi)))
        phi_td = max(-cfg.max_touchdown_angle_rad, min(cfg.max_touchdown_angle_rad, phi_td))
        for i in range(len(self.legs)):
            g = self.group[i]
            link1_abs = theta + hip_q[i]
            if stance is not None and g == stance:
                gains = cfg.back if g == 0 else cfg.front
                thrust = gains.hip_thrust_n_m
                thrust += gains.hip_thrust_per_speed_n_m_s_per_m * max(
                    0.0, cfg.target_speed_m_per_s - v
                )
                tau_hip = -thrust + gains.pitch_kp_n_m_per_rad * (theta - gains.pitch_ref_rad)
                tau_hip += gains.pitch_kd_n_m_s_per_rad * theta_rate
                knee_ref = gains.extend_c_angle_rad - link1_abs
                tau_knee = (
                    gains.knee_kp_n_m_per_rad * (knee_ref - knee_q[i])
                    - gains.knee_kd_n_m_s_per_rad * knee_v[i]
                )
                app = gains.appendage_compression if s_v[i] >= 0 else gains.appendage_extension
            else:
                # Both pairs in the air servo link 1 to the placement angle; the landing pair
                # sets its C for touchdown, the pair that just lifted off turns it away.
                self._touchdown_angle[g] = phi_td
                hip_ref = phi_td - theta
                c_ref = sw.retract_c_angle_rad if g == retracted else alpha_td
                knee_ref = c_ref - (theta + hip_ref)
                tau_hip = (
                    sw.hip_kp_n_m_per_rad * (hip_ref - hip_q[i])
                    - sw.hip_kd_n_m_s_per_rad * hip_v[i]
                )
                tau_knee = (
                    sw.knee_kp_n_m_per_rad * (knee_ref - knee_q[i])
                    - sw.knee_kd_n_m_s_per_rad * knee_v[i]
                )
                app = sw.appendage
            app = min(max(app, p.appendage_min), p.appendage_max)
            self._appendage[i] = app
            self._k_eff[i] = kinematics.effective_stiffness(p, self._psi[i], app)
            lo, hi = motor_torque_limits(p, self._hip_max, float(hip_v[i]))
            self._ctrl[self._a_hip[i]] = min(max(tau_hip, lo), hi)
            lo, hi = motor_torque_limits(p, self._knee_max, float(knee_v[i]))
            self._ctrl[self._a_knee[i]] = min(max(tau_knee, lo), hi)
            self._ctrl[self._a_k[i]] = kinematics.slide_stiffness_factor(p, self._psi[i], app)
        return self._ctrl

    def _update_phase(
        self, data: mujoco.MjData, contact: np.ndarray, psi_group: np.ndarray
    ) -> bool:
        cfg = self.cfg
        ph = self.phase
        stance = _STANCE_OF.get(ph)
        new = None
        if stance is not None:
            self._no_contact[stance] = 0 if contact[stance] else self._no_contact[stance] + 1
            if (
                self._no_contact[stance] >= cfg.debounce_steps
                or psi_group[stance] >= cfg.lift_off_psi_rad
            ):
                new = Phase(ph + 1)
                self._stance_time[stance] = float(data.time) - self._phase_start
        else:
            lands = 1 if ph == Phase.FLIGHT_AFTER_BACK else 0
            if contact[lands]:
                new = Phase((ph + 1) % 4)
                self._no_contact[lands] = 0
        if new is None:
            return False
        self.phase = new
        self._phase_start = float(data.time)
        return True

    def telemetry(self) -> dict[str, float | np.ndarray]:
        return {
            "phase": float(self.phase),
            "psi_rad": self._psi.copy(),
            "appendage": self._appendage.copy(),
            "k_eff_n_per_m": self._k_eff.copy(),
            "touchdown_angle_rad": self._touchdown_angle.copy(),
            "foot_contact": self._contact.astype(float),
            "speed_m_per_s": self._speed,
        }


def make_bound(
    cfg: BoundConfig, params: QuadrupedParams, variant: str, model: mujoco.MjModel
) -> BoundingController:
    return BoundingController(cfg, params, variant, model)
