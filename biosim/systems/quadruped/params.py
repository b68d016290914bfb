"""Parameters of the C-leg quadruped (SI units: m, kg, s, N).

Physical defaults are [cleg] Table 2 (cited there to its ref. [10]); the choices the thesis
does not make are marked [C] (reasons in README). A *planar* leg lumps the leg pair of the
bound ([cleg] Sec. 2.1: the front legs move together and so do the hind legs; its mass terms carry
4 m1 + 4 m2), so it has twice the mass, inertia and stiffness of one physical leg and its
motors twice the torque; a *spatial* leg is one physical leg. The same values drive both.
"""

from __future__ import annotations

import math
from typing import Annotated, ClassVar, Literal

from pydantic import Field, Strict

from biosim.core.randomize import PerturbationScale
from biosim.core.schema import bounded, params_dataclass

PositiveInt = Annotated[int, Strict(), Field(gt=2, le=64)]
# Physically meaningful ranges (SI): absurd values are rejected before anything is built.
Mass = bounded(1e-6, 1e4)  # kg
Length = bounded(1e-4, 10.0)  # m
Inertia = bounded(1e-9, 1e4)  # kg m^2
Stiffness = bounded(1e-3, 1e9)  # N/m
Torque = bounded(1e-6, 1e6)  # N m
Factor = bounded(1e-3, 1e3)  # appendage stiffness factor
Angle = bounded(-2 * math.pi, 2 * math.pi)  # rad

#: [cleg] Table 2: psi runs -0.8722 .. +0.8722 rad each cycle (Table 1: psi(0) = -0.8722).
PSI_RANGE_RAD = 0.8722


@params_dataclass
class QuadrupedParams:
    """The robot, its C-legs and the ground.

    Attributes:
        body_mass_kg: M. [cleg] Table 2.
        body_pitch_inertia_kg_m2: I about the pitch axis. [cleg] Table 2.
        hip_spacing_m: 2L, hip to hip; the body COM is midway (L = 0.4 m). [cleg] Table 2.
        hip_half_width_m: lateral half distance of the spatial hips [C: the thesis is planar].
        link1_length_m: l1. [cleg] Table 2.
        link1_mass_kg: m1, COM at l1/2 [C]. [cleg] Table 2.
        link1_inertia_kg_m2: I1 about its COM. [cleg] Table 2.
        c_leg_radius_m: r_l of the C. [cleg] Table 2 (l2 = 2 r_l = 0.325 m).
        c_leg_mass_kg: m2, at the arc centroid [C]. [cleg] Table 2.
        c_leg_inertia_kg_m2: I2 about its COM. [cleg] Table 2.
        c_leg_arc_half_angle_rad: half the central angle of the arc, centred opposite the
            knee. 2 * 0.8722 covers the Table 2 psi range exactly (derived; see README); 0.1 rad
            of margin each side [C].
        n_arc_capsules: capsules along the arc (polygon error < 0.2 % of the rolling radius).
        arc_capsule_radius_m: tube radius of the arc; the capsule axes lie on r_l minus it, so
            the rolling surface is at r_l.
        friction: mu, sliding friction of every contact. [cleg] Table 2.
        incline_rad: theta_p, ground slope rising along +x. [cleg] Sec. 3.3.
        leg_stiffness_n_per_m: k of one physical leg along its chord. [cleg] Table 2.
        stiffness_law: ``consistent`` (default): k_eff = k cos(c psi), positive over the whole
            stance [C]; ``as_published``: k cos(C (psi + psi0)) with C = 10,
            clamped at 0 (it is negative over much of the sweep; derived, see README).
        consistent_law_c: c of the consistent law; c < pi / (2 * 0.8722) keeps k_eff > 0 [C].
        published_law_c: C of the printed law. [cleg] Table 2.
        published_law_psi0_rad: psi0 of the printed law; never given a number in [cleg];
            0 makes the law even in psi [C].
        appendage_min, appendage_max: range of the sliding appendage, as the factor it
            multiplies k_eff by [C: the thesis gives the mechanism, no numbers].
        chord_travel_m: largest chord compression before the slide's hard stop [C].
        chord_damping_n_s_per_m: viscous damping of one physical leg's chord (zeta ~ 0.1;
            see README) [C].
        joint_damping_n_m_s_per_rad: hip and knee damping per physical leg [C].
        hip_torque_max_n_m, knee_torque_max_n_m: motor limits per physical leg [C: the thesis
            gives none; first guess +-40 N m]. Sized from the load the bound puts
            on the knee: a pair carries the body only during its own ~0.07 s stance of a
            ~0.35 s stride, so a back leg sees ~370 N on average in stance and ~750 N at the
            90th percentile (measured, planar); the C standing at psi takes that load on the
            lever r_l sin(2 |psi|) (the horizontal knee-to-contact offset of the chord
            2 r_l cos psi), 0.16 m at the landing psi of about -0.7 rad, i.e. ~60 N m for the
            mean and ~120 N m for the peak load. The knee gets 100 N m; the stance hip, which
            only servoes pitch and adds the sweep thrust, 80 N m (it peaks at 45-55 N m). With
            +-40 N m the knee saturates for 91 % of back stance and the bound does not exceed
            ~8.7 m in 10 s (README). ~100 N m peak at the joint is the class of motor that
            quadrupeds of this mass carry.
        motor_model: ``torque_speed_line`` (default): every hip and knee torque is limited to
            the line of a voltage-limited DC motor reflected through its gear, see
            :func:`motor_torque_limits`, which the model's motor actuators apply at every
            physics step (``builder._add_motor``); ``ideal``: the constant limits above only
            (the torque source of earlier versions, kept for before/after comparisons).
        motor_gear_ratio: N of the hip and knee actuators [C: a quasi-direct-drive actuator,
            a large-gap-diameter BLDC with one planetary stage; the MIT Mini Cheetah's
            actuator uses 6:1, for a 9 kg robot: 8:1 because this robot is 23 kg and needs
            80-100 N m at the joint from a rotor of the same class]. The joint torque limits
            above are its stall torques, so the rotor stalls at limit / N (10 N m hip,
            12.5 N m knee).
        motor_no_load_speed_rad_per_s: rotor no-load speed at the bus voltage [C: 320 rad/s,
            ~3060 rpm], i.e. 320 / N = 40 rad/s at the joint: the order of the ~40 rad/s
            output speed of Mini-Cheetah-class QDD actuators. Peak motoring power of the line
            is tau_stall omega_0 / 4: 800 W (hip), 1000 W (knee) per physical leg.
        contact_timeconst_s: solref time constant of the ground contact [C].
        gravity_m_per_s2: g.
    """

    body_mass_kg: Mass = 23.0
    body_pitch_inertia_kg_m2: Inertia = 1.091
    hip_spacing_m: Length = 0.8
    hip_half_width_m: Length = 0.15
    link1_length_m: Length = 0.325
    link1_mass_kg: Mass = 0.85
    link1_inertia_kg_m2: Inertia = 0.020
    c_leg_radius_m: Length = 0.1625
    c_leg_mass_kg: Mass = 0.82
    c_leg_inertia_kg_m2: Inertia = 0.019
    c_leg_arc_half_angle_rad: Annotated[float, Strict(), Field(gt=0.5, lt=math.pi)] = (
        2 * PSI_RANGE_RAD + 0.1
    )
    n_arc_capsules: PositiveInt = 18
    arc_capsule_radius_m: Length = 0.012
    friction: bounded(1e-4, 10.0) = 0.35
    incline_rad: bounded(-0.5, 0.5) = 0.1
    leg_stiffness_n_per_m: Stiffness = 3600.0
    stiffness_law: Literal["consistent", "as_published"] = "consistent"
    consistent_law_c: Annotated[float, Strict(), Field(ge=0, lt=math.pi / (2 * PSI_RANGE_RAD))] = (
        1.0
    )
    published_law_c: bounded(-1e3, 1e3) = 10.0
    published_law_psi0_rad: Angle = 0.0
    appendage_min: Factor = 0.5
    appendage_max: Factor = 2.0
    chord_travel_m: Length = 0.12
    chord_damping_n_s_per_m: bounded(0.0, 1e9) = 44.0
    joint_damping_n_m_s_per_rad: bounded(0.0, 1e6) = 0.05
    hip_torque_max_n_m: Torque = 80.0
    knee_torque_max_n_m: Torque = 100.0
    motor_model: Literal["torque_speed_line", "ideal"] = "torque_speed_line"
    motor_gear_ratio: bounded(1.0, 1e3) = 8.0
    motor_no_load_speed_rad_per_s: bounded(1e-3, 1e5) = 320.0
    contact_timeconst_s: bounded(1e-6, 1.0) = 0.01
    gravity_m_per_s2: bounded(1e-3, 1e3) = 9.81

    def __post_init__(self) -> None:
        if self.appendage_max < self.appendage_min:
            raise ValueError(
                f"params.appendage_max={self.appendage_max!r} must be >= appendage_min"
            )
        if self.arc_capsule_radius_m >= 0.5 * self.c_leg_radius_m:
            raise ValueError(
                f"params.arc_capsule_radius_m={self.arc_capsule_radius_m!r} must be below "
                "half the C radius"
            )

    @property
    def half_spacing_m(self) -> float:
        """L, hip to body COM ([cleg] Table 2: 2L = 0.8 m)."""
        return 0.5 * self.hip_spacing_m

    @property
    def joint_no_load_speed_rad_per_s(self) -> float:
        """omega_0 at the joint: the rotor no-load speed reflected through the gear."""
        return self.motor_no_load_speed_rad_per_s / self.motor_gear_ratio

    @property
    def leg_length_m(self) -> float:
        """Hip to ground at the home pose: l1 + 2 r_l (0.65 m, [cleg] Sec. 3.3)."""
        return self.link1_length_m + 2.0 * self.c_leg_radius_m


def motor_torque_limits(
    params: QuadrupedParams, stall_torque_n_m: float, speed_rad_per_s: float
) -> tuple[float, float]:
    """(lowest, highest) joint torque a motor can give at joint speed omega.

    ``torque_speed_line``: the voltage-limited DC motor through gear N. Driving in the
    direction of motion (motoring) it gives at most tau_s (1 - |omega| / omega_0), nothing
    beyond omega_0; braking (torque against the motion, back-EMF helping) it is limited by its
    current, i.e. tau_s. tau_s is the joint stall torque (the hip/knee limit), omega_0 =
    motor_no_load_speed / N. ``ideal``: +-tau_s at every speed. The model's motor actuators
    (``builder._add_motor``) reach exactly this range for |omega| <= omega_0; beyond omega_0
    full drive voltage still brakes by tau_s (|omega| / omega_0 - 1), inside this range.
    """
    ts = stall_torque_n_m
    if params.motor_model == "ideal":
        return -ts, ts
    drive = ts * max(0.0, 1.0 - abs(speed_rad_per_s) / params.joint_no_load_speed_rad_per_s)
    return (-ts, drive) if speed_rad_per_s >= 0 else (-drive, ts)


@params_dataclass
class QuadrupedInitialState:
    """Initial state, relative to the slope ([cleg] Table 1; see README "Initial state").

    Table 1 gives every angle 0: the home pose, body parallel to the slope, links 1
    perpendicular to it, both C's standing on their mid-arc (psi = 0), body COM 0.40 m ahead of
    and 0.65 m above the back toe ([cleg] Sec. 3.3). Table 1's psi = -0.8722 is the start of the
    stance sweep; with a rolling C it cannot hold at the same time as the home pose (the chord
    is at psi from the ground normal), so the home pose wins (README "Initial state").

    Attributes:
        pitch_rad: theta, body pitch relative to the slope, + nose up.
        back_hip_rad, front_hip_rad: theta1, theta3.
        back_knee_rad, front_knee_rad: C-link rotation relative to link 1.
        forward_speed_m_per_s: body velocity along the slope [C: velocities not given].
        pitch_rate_rad_per_s: body pitch rate, + nose up [C]; a bound enters back stance
            pitching up.
        clearance_m: start this far above the slope (settles onto the legs).
        perturbation_scale: seeded normal perturbation of the fields in ``perturbation_sd``
            (standard deviations at scale 1, clipped to each field's range: the clearance
            stays >= 0); 0 = off (README "Randomisation").
    """

    pitch_rad: Angle = 0.0
    back_hip_rad: Angle = 0.0
    front_hip_rad: Angle = 0.0
    back_knee_rad: Angle = 0.0
    front_knee_rad: Angle = 0.0
    forward_speed_m_per_s: bounded(-100.0, 100.0) = 0.0
    pitch_rate_rad_per_s: bounded(-1e3, 1e3) = 0.0
    clearance_m: bounded(0.0, 10.0) = 0.002
    perturbation_scale: PerturbationScale = 0.0

    perturbation_sd: ClassVar[dict[str, float]] = {
        "pitch_rad": 0.02,
        "forward_speed_m_per_s": 0.05,
        "pitch_rate_rad_per_s": 0.05,
        "clearance_m": 0.001,
    }
