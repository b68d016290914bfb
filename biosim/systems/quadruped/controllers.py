"""The four-phase bounding controller of [cleg] Sec. 2.1 / 3.3, closed-loop.

Phases ([cleg] Fig. 2.1): back stance -> flight -> front stance -> flight. Switches come from
contact and leg state, never from a clock:

* stance -> flight when the stance pair has lost ground contact for ``debounce_steps`` control
  steps (or its psi passes ``lift_off_psi_rad``, the Table 2 sweep end, which forces lift-off);
* flight -> next stance at the touchdown of the other pair.

Per leg role (every torque limited by the per-leg motor model of the params: stall torques
hip 80 and knee 100 N m, sized in :class:`QuadrupedParams`, on the torque-speed line of
:func:`params.motor_torque_limits`, 40 rad/s no-load speed at the joint by default; the
line is MuJoCo's, see ``builder._add_motor``, the controller sets the drive voltage):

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

The chord spring force -k_eff(psi) * appendage * compression is set every control period
(``sim.ctrl_dt_s``, 2 ms in the configs) through the ``c_leg_stiffness_*`` actuators (ctrl =
appendage * factor(psi) * cos^2 psi, see :func:`kinematics.slide_stiffness_factor`).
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


# The pair that just lifted off (turns its C away), per phase; group 0 = back, 1 = front.
_RETRACTED = (1, 0, 0, 1)
_BODY = mujoco.mjtObj.mjOBJ_BODY


class BoundingController:
    """Four-phase bound with contact-driven switches and foot-placement speed control.

    ctrl layout: per leg (builder order) hip, knee motors, then the chord springs. The same
    commands go to both legs of a spatial pair.

    The step runs at every control period, so it is written for speed: ids, gains and
    constants are resolved once here, the state is read through views bound at :meth:`reset`,
    psi comes from the C's axis (no per-step arrays), the laws are inlined and the telemetry
    arrays are views of one buffer filled once per step. ``test_quadruped_controller.py`` (tests/)
    checks it against the same controller written plainly with the library functions.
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
        legs = self.legs
        n = self._n_legs = len(legs)
        jnt = model.joint
        self._hip_q = [int(jnt(names.hip(g)).qposadr[0]) for g in legs]
        self._hip_v = [int(jnt(names.hip(g)).dofadr[0]) for g in legs]
        self._knee_q = [int(jnt(names.knee(g)).qposadr[0]) for g in legs]
        self._knee_v = [int(jnt(names.knee(g)).dofadr[0]) for g in legs]
        self._s_v = [int(jnt(names.chord_slide(g)).dofadr[0]) for g in legs]
        self._rim = [int(model.site(names.rim_site(g)).id) for g in legs]
        self._centre = [int(model.site(names.centre_site(g)).id) for g in legs]
        act = lambda name: int(model.actuator(name).id)  # noqa: E731
        self._a_hip = [act(names.hip_motor(g)) for g in legs]
        self._a_knee = [act(names.knee_motor(g)) for g in legs]
        self._a_k = [act(names.stiffness_actuator(g)) for g in legs]
        self._group_l = [int(g) for g in self.group]
        self._group_legs = [[i for i in range(n) if self._group_l[i] == g] for g in (0, 1)]
        # Contacts: a floor contact of any geom of a leg's contact group (its arc capsules)
        # marks that leg's pair (ContactReader's rule: the geom that is not the ground).
        reader = ContactReader(model, contact_groups(p, variant))  # rows: legs, then body
        self._is_ground = [bool(x) for x in reader.is_ground]
        self._pair_of_geom = [
            self._group_l[int(r)] if 0 <= r < n else -1 for r in reader.geom_group
        ]
        self._trunk = model.body(names.TRUNK).id
        # psi (kinematics.contact_psi) from the C's own axis: the rim site is the C body's
        # origin (the knee) and the centre site sits at -r along its z axis, so
        # knee - (centre - r n) = r (z + n) and psi = atan2(z . t, z . n + 1), z the C body's
        # z axis in the world (a column of xmat). Checked here on the compiled model.
        r = p.c_leg_radius_m
        self._c_body = [int(model.site_bodyid[i]) for i in self._rim]
        for rim, centre, body in zip(self._rim, self._centre, self._c_body, strict=True):
            if not (
                int(model.site_bodyid[centre]) == body
                and np.array_equal(model.site_pos[rim], [0.0, 0.0, 0.0])
                and np.allclose(model.site_pos[centre], [0.0, 0.0, -r], rtol=0, atol=1e-12)
            ):
                raise ValueError("quadruped: the C sites are not where the controller reads psi")
        self._frame = (*self.tangent.tolist(), *self.normal.tolist())
        self._vel6 = np.zeros(6)
        self._data = None
        # Gains, resolved once (the clip of the appendage is applied to each set value).
        sw = cfg.swing
        clip = lambda a: min(max(a, p.appendage_min), p.appendage_max)  # noqa: E731
        self._stance_gains = [
            (
                gn.pitch_ref_rad,
                gn.pitch_kp_n_m_per_rad,
                gn.pitch_kd_n_m_s_per_rad,
                gn.hip_thrust_n_m,
                gn.hip_thrust_per_speed_n_m_s_per_m,
                gn.knee_kp_n_m_per_rad,
                gn.knee_kd_n_m_s_per_rad,
                gn.extend_c_angle_rad,
                clip(gn.appendage_compression),
                clip(gn.appendage_extension),
            )
            for gn in (cfg.back, cfg.front)
        ]
        self._swing_gains = (
            sw.hip_kp_n_m_per_rad,
            sw.hip_kd_n_m_s_per_rad,
            sw.knee_kp_n_m_per_rad,
            sw.knee_kd_n_m_s_per_rad,
            sw.retract_c_angle_rad,
            sw.touchdown_c_angle_rad,
            clip(sw.appendage),
        )
        self._leg_rows = list(
            zip(
                range(n),
                self._group_l,
                self._hip_q,
                self._hip_v,
                self._knee_q,
                self._knee_v,
                self._s_v,
                self._a_hip,
                self._a_knee,
                self._a_k,
                strict=True,
            )
        )
        consistent = p.stiffness_law == "consistent"
        self._const = (
            p.incline_rad,
            cfg.debounce_steps,
            cfg.lift_off_psi_rad,
            cfg.target_speed_m_per_s,
            cfg.speed_gain_s,
            p.c_leg_radius_m * math.sin(sw.touchdown_c_angle_rad),
            p.link1_length_m,
            cfg.max_touchdown_angle_rad,
            p.joint_no_load_speed_rad_per_s,
            p.motor_model == "ideal",
            consistent,
            p.consistent_law_c if consistent else p.published_law_c,
            p.published_law_psi0_rad,
            p.leg_stiffness_n_per_m,
            p.hip_torque_max_n_m,
            p.knee_torque_max_n_m,
        )
        # Telemetry: views of one buffer, written by one assignment per step.
        self._tel = np.zeros(2 + 3 * n + 4)
        t = self._tel
        self._psi = t[2 : 2 + n]
        self._appendage = t[2 + n : 2 + 2 * n]
        self._k_eff = t[2 + 2 * n : 2 + 3 * n]
        self._touchdown_angle = t[2 + 3 * n : 4 + 3 * n]
        self._contact = t[4 + 3 * n : 6 + 3 * n]
        self._telemetry = {
            "phase": t[0:1].reshape(()),
            "psi_rad": self._psi,
            "appendage": self._appendage,
            "k_eff_n_per_m": self._k_eff,
            "touchdown_angle_rad": self._touchdown_angle,
            "foot_contact": self._contact,
            "speed_m_per_s": t[1:2].reshape(()),
        }

    def _bind(self, data: mujoco.MjData) -> None:
        """Views of ``data`` the step reads (valid for the life of ``data``)."""
        self._data = data
        self._qpos, self._qvel = data.qpos, data.qvel
        self._xmat_trunk = data.xmat[self._trunk]
        self._cvel_trunk = data.cvel[self._trunk]
        ids = self._c_body
        step = ids[1] - ids[0] if len(ids) > 1 else 1
        xmat = data.xmat
        if step > 0 and ids == list(range(ids[0], ids[0] + step * len(ids), step)):
            # a view: per C, its z axis (column 2 of the row-major xmat)
            self._z_axes = xmat[ids[0] : ids[-1] + 1 : step, 2::3]
        else:
            self._z_axes = None

    def reset(self, model: mujoco.MjModel, data: mujoco.MjData, rng: np.random.Generator) -> None:
        self._ctrl = np.zeros(model.nu)
        self._out = [0.0] * model.nu
        self.phase = Phase.FLIGHT_AFTER_FRONT
        self._ph = int(self.phase)
        self._phase_start = float(data.time)
        self._no_contact = [0, 0]
        self._stance_time = [self.cfg.stance_time_init_s] * 2
        self._td = [0.0, 0.0]
        self._tel[:] = 0.0
        self._appendage[:] = 1.0
        self._bind(data)

    def __call__(self, model: mujoco.MjModel, data: mujoco.MjData) -> np.ndarray:
        if data is not self._data:
            self._bind(data)
        (
            incline,
            debounce,
            lift_off,
            vdes,
            speed_gain,
            r_sin_td,
            l1,
            max_td,
            w0,
            ideal,
            consistent,
            law_c,
            law_psi0,
            k_leg,
            hip_max,
            knee_max,
        ) = self._const
        n = self._n_legs
        atan2, cos = math.atan2, math.cos
        # -- contacts, per pair (back, front)
        c0 = c1 = False
        if data.ncon:
            ground, pair_of = self._is_ground, self._pair_of_geom
            for a, b in data.contact.geom.tolist():  # the ncon contacts
                if ground[a]:
                    g = pair_of[b]
                elif ground[b]:
                    g = pair_of[a]
                else:
                    continue
                if g == 0:
                    c0 = True
                elif g == 1:
                    c1 = True
        # -- body pitch relative to the slope, its rate, and every dot product of the step
        xm = self._xmat_trunk
        theta = atan2(xm[6], xm[0]) - incline
        # world angular velocity about -y of the trunk (cvel is (rot, lin) at the subtree COM)
        theta_rate = -float(self._cvel_trunk[1])
        mujoco.mj_objectVelocity(model, data, _BODY, self._trunk, self._vel6, 0)
        t0, t1, t2, n0, n1, n2 = self._frame
        _, _, _, v0, v1, v2 = self._vel6.tolist()
        v = v0 * t0 + v1 * t1 + v2 * t2  # along the slope
        z_axes = self._z_axes if self._z_axes is not None else data.xmat[self._c_body][:, 2::3]
        psi = [
            atan2(z0 * t0 + z1 * t1 + z2 * t2, z0 * n0 + z1 * n1 + z2 * n2 + 1.0)
            for z0, z1, z2 in z_axes.tolist()
        ]
        # -- phase switches ([cleg] Sec. 2.1): contact- and state-driven, never clocked
        ph = self._ph
        if ph == 0 or ph == 2:
            st = ph >> 1
            nc = 0 if (c1 if st else c0) else self._no_contact[st] + 1
            self._no_contact[st] = nc
            idx = self._group_legs[st]
            acc = 0
            for j in idx:
                acc += psi[j]
            if nc >= debounce or acc / len(idx) >= lift_off:
                now = float(data.time)
                self._stance_time[st] = now - self._phase_start
                self._phase_start = now
                ph += 1
        elif c1 if ph == 1 else c0:  # the landing pair touches down
            self._no_contact[1 if ph == 1 else 0] = 0
            self._phase_start = float(data.time)
            ph = (ph + 1) % 4
        if ph != self._ph:
            self._ph = ph
            self.phase = Phase(ph)
        stance = ph >> 1 if ph == 0 or ph == 2 else -1
        retracted = _RETRACTED[ph]
        # -- Raibert foot placement: foot x_f ahead of the hip along the slope at touchdown
        t_s = (self._stance_time[0] + self._stance_time[1]) / 2.0
        x_f = v * t_s / 2.0 + speed_gain * (v - vdes)
        phi_td = math.asin(max(-1.0, min(1.0, (x_f - r_sin_td) / l1)))
        phi_td = max(-max_td, min(max_td, phi_td))
        # -- per leg
        q, qd = self._qpos.tolist(), self._qvel.tolist()
        out, td = self._out, self._td
        apps, keffs = [0.0] * n, [0.0] * n
        hkp, hkd, skp, skd, retract, alpha_td, swing_app = self._swing_gains
        for i, g, iq_h, iv_h, iq_k, iv_k, iv_s, a_h, a_k, a_s in self._leg_rows:
            hq, hv = q[iq_h], qd[iv_h]
            kq, kv = q[iq_k], qd[iv_k]
            if g == stance:
                pref, pkp, pkd, th0, tps, kkp, kkd, ext, app_c, app_e = self._stance_gains[g]
                thrust = th0
                thrust += tps * max(0.0, vdes - v)
                tau_hip = -thrust + pkp * (theta - pref)
                tau_hip += pkd * theta_rate
                tau_knee = kkp * (ext - (theta + hq) - kq) - kkd * kv
                app = app_c if qd[iv_s] >= 0 else app_e
            else:
                # Both pairs in the air servo link 1 to the placement angle; the landing pair
                # sets its C for touchdown, the pair that just lifted off turns it away.
                td[g] = phi_td
                hip_ref = phi_td - theta
                knee_ref = (retract if g == retracted else alpha_td) - (theta + hip_ref)
                tau_hip = hkp * (hip_ref - hq) - hkd * hv
                tau_knee = skp * (knee_ref - kq) - skd * kv
                app = swing_app
            ps = psi[i]
            # the stiffness law (kinematics.stiffness_factor), inlined
            f = cos(law_c * ps) if consistent else max(0.0, cos(law_c * (ps + law_psi0)))
            apps[i] = app
            keffs[i] = k_leg * app * f
            c = cos(ps)
            out[a_s] = app * f * c * c
            # motors: the ideal source takes the torque; the DC motor (builder._add_motor) the
            # drive voltage u that gives it at the current speed, MuJoCo applying the back-EMF
            # and the current limit at every step (the line of params.motor_torque_limits)
            if ideal:
                out[a_h] = min(max(tau_hip, -hip_max), hip_max)
                out[a_k] = min(max(tau_knee, -knee_max), knee_max)
            else:
                out[a_h] = min(max(tau_hip / hip_max + hv / w0, -1.0), 1.0)
                out[a_k] = min(max(tau_knee / knee_max + kv / w0, -1.0), 1.0)
        self._ctrl[:] = out
        self._tel[:] = [float(ph), v, *psi, *apps, *keffs, td[0], td[1], float(c0), float(c1)]
        return self._ctrl

    def telemetry(self) -> dict[str, float | np.ndarray]:
        """Controller state of the last step; views, valid until the next step."""
        return self._telemetry


def make_bound(
    cfg: BoundConfig, params: QuadrupedParams, variant: str, model: mujoco.MjModel
) -> BoundingController:
    return BoundingController(cfg, params, variant, model)
