"""MjSpec builder of the C-leg quadruped ([cleg] Table 2; a rigid rolling arc, README).

Frame: x forward, z up, the robot in the x-z plane; every hinge turns about -y, so a positive
angle is counter-clockwise in a side view with x to the right (the thesis's sign). The ground is
a plane tilted by the incline about y, rising along +x.

Each leg::

    trunk --hip--> link1 (l1, m1, I1) --knee--> c_leg_mount --c_leg_chord (slide)--> c_leg

``c_leg`` is the rigid C: a circular arc of radius r_l through the knee, built from capsules
centred opposite the knee, so it rolls on the ground and the contact point travels along the
arc (chord knee-contact = 2 r_l cos psi). The chord slide lets the arc move toward the knee
along its diameter; its spring is the actuator ``c_leg_stiffness_<leg>``
(force = -k * ctrl * compression), whose ctrl the controller sets every control period from psi
and the sliding appendage (:func:`kinematics.slide_stiffness_factor`). The hip and knee motors
are voltage-limited DC motors whose torque-speed line MuJoCo applies at every step
(:func:`_add_motor`).

Variants: ``planar`` (planar root x, z, pitch; legs ``back``/``front``, each the lumped pair:
twice one leg's mass, inertia, stiffness and torque) and ``spatial`` (free root; four legs).
"""

from __future__ import annotations

import math

import mujoco
import numpy as np

from biosim.core import spec_utils
from biosim.core.contact import ContactGroups
from biosim.errors import BuildError
from biosim.systems.quadruped import kinematics, names
from biosim.systems.quadruped.params import QuadrupedParams

VARIANTS = ("planar", "spatial")

_AXIS = [0.0, -1.0, 0.0]  # + counter-clockwise in the side view
_TINY_MASS = 1e-3  # kg of the knee mount (no DOF of its own: the knee turns mount and arc)
_TINY_INERTIA = 1e-6
_ROBOT_CONTYPE = 2  # robot geoms collide with the floor only, never with each other
_ROBOT_CONAFFINITY = 1
_LINK1_RADIUS = 0.02
_TRUNK_HALF = (0.45, 0.05)  # half length and half height of the body box [C]
_LEG_RGBA = [0.85, 0.55, 0.2, 1]


def lump(variant: str) -> int:
    """Physical legs per model leg: 2 in the planar model (a leg pair), 1 in the spatial one."""
    return 2 if variant == "planar" else 1


def legs(variant: str) -> tuple[str, ...]:
    """Model legs of ``variant`` in builder order."""
    return names.PLANAR_LEGS if variant == "planar" else names.SPATIAL_LEGS


def contact_groups(params: QuadrupedParams, variant: str) -> ContactGroups:
    """One contact group per model leg (its C's arc capsules, the feet), then ``body``.

    ``body`` holds every geom that is not a foot: the trunk box and the link-1 capsules (the
    knee mounts carry no geom). Any floor contact of it is a fall.
    """
    groups = {
        leg: tuple(names.arc_geom(leg, j) for j in range(params.n_arc_capsules))
        for leg in legs(variant)
    }
    groups[names.BODY_GROUP] = (names.TRUNK_GEOM,) + tuple(
        names.link1_geom(leg) for leg in legs(variant)
    )
    return ContactGroups(groups=groups, ground=(names.FLOOR,), cop_groups=legs(variant))


def build(params: QuadrupedParams, variant: str = "planar") -> mujoco.MjSpec:
    """Build the quadruped on its incline.

    Args:
        params: robot parameters (SI).
        variant: ``planar`` or ``spatial``.

    Returns:
        An uncompiled spec; sim options are set by the runner.

    Raises:
        BuildError: unknown variant.
    """
    if variant not in VARIANTS:
        raise BuildError(f"quadruped: unknown variant {variant!r}; expected one of {VARIANTS}")
    p = params
    kinematics.check_published_law(p)
    spec = spec_utils.new_spec(names.MODEL, gravity=(0.0, 0.0, -p.gravity_m_per_s2))
    spec_utils.add_light(spec, (0.0, -1.0, 4.0))
    floor = spec_utils.add_floor(
        spec, size=60.0, tilt_about_y_rad=p.incline_rad, friction=p.friction, name=names.FLOOR
    )
    floor.solref = [p.contact_timeconst_s, 1.0]

    n = lump(variant)
    trunk = spec.worldbody.add_body(name=names.TRUNK)
    trunk.info = "quadruped.builder: the body ([cleg] Table 2 M, I)"
    half_w = 0.06 if variant == "planar" else p.hip_half_width_m + 0.03
    ixx = p.body_mass_kg * ((2 * half_w) ** 2 + (2 * _TRUNK_HALF[1]) ** 2) / 12.0
    spec_utils.set_inertia(
        trunk,
        p.body_mass_kg,
        [0, 0, 0],
        [ixx, p.body_pitch_inertia_kg_m2, p.body_pitch_inertia_kg_m2 + 0.5 * ixx],
    )
    if variant == "planar":
        for jname, jtype, axis in (
            (names.ROOT_X, mujoco.mjtJoint.mjJNT_SLIDE, [1.0, 0.0, 0.0]),
            (names.ROOT_Z, mujoco.mjtJoint.mjJNT_SLIDE, [0.0, 0.0, 1.0]),
            (names.ROOT_PITCH, mujoco.mjtJoint.mjJNT_HINGE, _AXIS),
        ):
            trunk.add_joint(
                name=jname, type=jtype, axis=axis
            ).info = "quadruped.builder: planar root"
    else:
        trunk.add_freejoint(name=names.ROOT_FREE)
    trunk.add_geom(
        name=names.TRUNK_GEOM,
        type=mujoco.mjtGeom.mjGEOM_BOX,
        size=[_TRUNK_HALF[0], half_w, _TRUNK_HALF[1]],
        rgba=[0.3, 0.45, 0.7, 1],
        contype=_ROBOT_CONTYPE,
        conaffinity=_ROBOT_CONAFFINITY,
    )
    trunk.add_site(name=names.TRUNK_SITE, size=[0.02, 0, 0], rgba=[1, 1, 0.2, 1])

    L = p.half_spacing_m
    for leg in legs(variant):
        x = -L if names.GROUP_OF[leg] == "back" else L
        y = (
            0.0
            if variant == "planar"
            else (p.hip_half_width_m if leg[1] == "l" else -p.hip_half_width_m)
        )
        _add_leg(spec, trunk, leg, [x, y, 0.0], n, p)
    return spec


def _add_leg(
    spec: mujoco.MjSpec,
    trunk: mujoco.MjsBody,
    leg: str,
    hip_pos: list[float],
    n: int,
    p: QuadrupedParams,
) -> None:
    l1 = p.link1_length_m
    link1 = trunk.add_body(name=names.link1(leg), pos=hip_pos)
    link1.info = f"quadruped.builder: link 1 of leg {leg}"
    spec_utils.set_inertia(
        link1, n * p.link1_mass_kg, [0, 0, -l1 / 2], [n * p.link1_inertia_kg_m2] * 3
    )
    link1.add_joint(
        name=names.hip(leg),
        type=mujoco.mjtJoint.mjJNT_HINGE,
        axis=_AXIS,
        damping=n * p.joint_damping_n_m_s_per_rad,
    ).info = f"quadruped.builder: hip of leg {leg} ([cleg] theta1/theta3)"
    link1.add_geom(
        name=names.link1_geom(leg),
        type=mujoco.mjtGeom.mjGEOM_CAPSULE,
        fromto=[0, 0, 0, 0, 0, -l1],
        size=[_LINK1_RADIUS, 0, 0],
        rgba=[0.55, 0.6, 0.65, 1],
        contype=_ROBOT_CONTYPE,
        conaffinity=_ROBOT_CONAFFINITY,
    )
    link1.add_site(name=names.hip_site(leg), size=[0.015, 0, 0])
    mount = link1.add_body(name=names.knee_mount(leg), pos=[0, 0, -l1])
    spec_utils.set_inertia(mount, _TINY_MASS, [0, 0, 0], [_TINY_INERTIA] * 3)
    mount.add_joint(
        name=names.knee(leg),
        type=mujoco.mjtJoint.mjJNT_HINGE,
        axis=_AXIS,
        damping=n * p.joint_damping_n_m_s_per_rad,
    ).info = f"quadruped.builder: knee of leg {leg} ([cleg] theta2/theta4)"
    mount.add_site(name=names.knee_site(leg), size=[0.015, 0, 0], rgba=[1, 0.3, 0.2, 1])
    _add_c(spec, mount, leg, n, p, slide=True)
    for motor, joint, limit in (
        (names.hip_motor(leg), names.hip(leg), p.hip_torque_max_n_m),
        (names.knee_motor(leg), names.knee(leg), p.knee_torque_max_n_m),
    ):
        _add_motor(spec, motor, joint, limit, n, p)


def _add_motor(
    spec: mujoco.MjSpec, motor: str, joint: str, stall: float, n: int, p: QuadrupedParams
) -> None:
    """Hip or knee motor of one model leg; its force is the torque per physical leg.

    ``torque_speed_line``: the voltage-limited DC motor through its gear as MuJoCo terms, so
    that the line holds at every physics step, not only when the controller runs: ctrl u in
    [-1, 1] is the drive voltage over the bus voltage, the force tau_s u - (tau_s / omega_0)
    omega (gain tau_s, velocity bias, the back-EMF), clamped to +-tau_s (the current limit).
    At joint speed omega that reaches exactly [-tau_s, tau_s (1 - omega / omega_0)] for
    0 <= omega <= omega_0 (mirrored for omega < 0), the line of
    :func:`params.motor_torque_limits`; above omega_0 full voltage brakes. The actuator's
    velocity is gear * omega (gear n lumps n physical legs), hence the n in the bias.
    ``ideal``: ctrl is the torque, limited to +-tau_s.
    """
    if p.motor_model == "ideal":
        spec.add_actuator(
            name=motor,
            target=joint,
            trntype=mujoco.mjtTrn.mjTRN_JOINT,
            gear=[float(n), 0, 0, 0, 0, 0],
            ctrlrange=[-stall, stall],
            ctrllimited=True,
        ).info = f"quadruped.builder: {motor}, ctrl = torque (N m) per physical leg"
        return
    spec.add_actuator(
        name=motor,
        target=joint,
        trntype=mujoco.mjtTrn.mjTRN_JOINT,
        gear=[float(n), 0, 0, 0, 0, 0],
        gaintype=mujoco.mjtGain.mjGAIN_FIXED,
        gainprm=[stall] + [0.0] * 9,
        biastype=mujoco.mjtBias.mjBIAS_AFFINE,
        biasprm=[0.0, 0.0, -stall / (n * p.joint_no_load_speed_rad_per_s)] + [0.0] * 7,
        ctrlrange=[-1.0, 1.0],
        ctrllimited=True,
        forcerange=[-stall, stall],
        forcelimited=True,
    ).info = (
        f"quadruped.builder: {motor}, voltage-limited DC motor, ctrl = voltage / bus voltage, "
        "force = torque (N m) per physical leg"
    )


def _add_c(
    spec: mujoco.MjSpec,
    parent: mujoco.MjsBody,
    leg: str,
    n: int,
    p: QuadrupedParams,
    slide: bool,
    quat: list[float] | None = None,
) -> mujoco.MjsBody:
    """The rigid C (arc capsules, mass at the arc centroid) on its chord slide.

    The body frame sits at the knee with -z toward the circle centre; the arc is centred on
    the point opposite the knee (central angle 0 at (0, 0, -2 r)).
    """
    r, rho = p.c_leg_radius_m, p.arc_capsule_radius_m
    c = parent.add_body(name=names.c_leg(leg), quat=quat or [1, 0, 0, 0])
    c.info = f"quadruped.builder: C-link of leg {leg}"
    com_z = -r - kinematics.arc_centroid_offset(p)
    spec_utils.set_inertia(c, n * p.c_leg_mass_kg, [0, 0, com_z], [n * p.c_leg_inertia_kg_m2] * 3)
    if slide:
        c.add_joint(
            name=names.chord_slide(leg),
            type=mujoco.mjtJoint.mjJNT_SLIDE,
            axis=[0.0, 0.0, 1.0],
            range=[0.0, p.chord_travel_m],
            limited=mujoco.mjtLimited.mjLIMITED_TRUE,
            damping=n * p.chord_damping_n_s_per_m,
        ).info = f"quadruped.builder: chord compression of leg {leg} (m)"
        spec.add_actuator(
            name=names.stiffness_actuator(leg),
            target=names.chord_slide(leg),
            trntype=mujoco.mjtTrn.mjTRN_JOINT,
            gaintype=mujoco.mjtGain.mjGAIN_AFFINE,
            gainprm=[0.0, -n * p.leg_stiffness_n_per_m, 0.0] + [0.0] * 7,
            biastype=mujoco.mjtBias.mjBIAS_NONE,
            ctrlrange=[0.0, p.appendage_max],
            ctrllimited=True,
        ).info = f"quadruped.builder: chord spring of leg {leg}, ctrl = slide stiffness / k"
    c.add_site(
        name=names.centre_site(leg), pos=[0, 0, -r], size=[0.012, 0, 0], rgba=[0.2, 0.9, 0.3, 1]
    )
    c.add_site(name=names.rim_site(leg), size=[0.008, 0, 0], rgba=[0.2, 0.9, 0.3, 1])
    b, m = p.c_leg_arc_half_angle_rad, p.n_arc_capsules
    rc = r - rho
    phis = np.linspace(-b, b, m + 1)
    for i in range(m):
        a0, a1 = phis[i], phis[i + 1]
        c.add_geom(
            name=names.arc_geom(leg, i),
            type=mujoco.mjtGeom.mjGEOM_CAPSULE,
            fromto=[
                rc * math.sin(a0),
                0,
                -r - rc * math.cos(a0),
                rc * math.sin(a1),
                0,
                -r - rc * math.cos(a1),
            ],
            size=[rho, 0, 0],
            rgba=_LEG_RGBA,
            friction=[p.friction, 0.005, 0.0001],
            solref=[p.contact_timeconst_s, 1.0],
            contype=_ROBOT_CONTYPE,
            conaffinity=_ROBOT_CONAFFINITY,
        )
    return c


def _rig_spec(
    params: QuadrupedParams, name: str, gravity: list[float], friction: float
) -> mujoco.MjSpec:
    spec = spec_utils.new_spec(name, gravity=tuple(gravity))
    spec_utils.add_light(spec, (0.0, -1.0, 3.0))
    floor = spec_utils.add_floor(spec, size=5.0, friction=friction, name=names.FLOOR)
    floor.solref = [params.contact_timeconst_s, 1.0]
    return spec


def build_roll_rig(params: QuadrupedParams) -> mujoco.MjSpec:
    """A free C on level ground (planar joints x, z, pitch at the centre), for the rolling check.

    The body frame is at the circle centre; the arc is centred on the bottom point. ``leg`` is
    ``rig``; joints ``rig_x``, ``rig_z``, ``rig_pitch``.
    """
    p = params
    spec = _rig_spec(p, "quadruped_roll_rig", [0, 0, -p.gravity_m_per_s2], p.friction)
    holder = spec.worldbody.add_body(name=names.RIG_HOLDER, pos=[0, 0, p.c_leg_radius_m])
    spec_utils.set_inertia(holder, _TINY_MASS, [0, 0, 0], [_TINY_INERTIA] * 3)
    for jname, jtype, axis in (
        (names.RIG_X, mujoco.mjtJoint.mjJNT_SLIDE, [1.0, 0.0, 0.0]),
        (names.RIG_Z, mujoco.mjtJoint.mjJNT_SLIDE, [0.0, 0.0, 1.0]),
        (names.RIG_PITCH, mujoco.mjtJoint.mjJNT_HINGE, _AXIS),
    ):
        holder.add_joint(name=jname, type=jtype, axis=axis)
    # Shift the C so that its centre sits at the holder origin (C frame is at the knee).
    mount = holder.add_body(name=names.RIG_MOUNT, pos=[0, 0, p.c_leg_radius_m])
    spec_utils.set_inertia(mount, _TINY_MASS, [0, 0, 0], [_TINY_INERTIA] * 3)
    _add_c(spec, mount, "rig", 1, p, slide=False)
    return spec


def build_leg_rig(
    params: QuadrupedParams, psi_rad: float, load_kg: float, friction: float = 1.5
) -> mujoco.MjSpec:
    """One C-leg under a static load along its chord, for the static stiffness check.

    A carriage (slides x and z, no rotation) of ``load_kg`` carries the knee; the C is turned
    by -2 psi so that it stands on its arc with the chord at psi from the ground normal, and
    gravity points along the chord (knee to contact), so the load on the chord is exactly the
    carriage's weight. The friction must exceed tan(psi).
    """
    p = params
    r = p.c_leg_radius_m
    g = p.gravity_m_per_s2
    spec = _rig_spec(
        p, "quadruped_leg_rig", [-g * math.sin(psi_rad), 0.0, -g * math.cos(psi_rad)], friction
    )
    alpha = -2.0 * psi_rad
    carriage = spec.worldbody.add_body(
        name=names.RIG_CARRIAGE, pos=[0, 0, r * (1 + math.cos(alpha)) + 1e-4]
    )
    spec_utils.set_inertia(carriage, load_kg, [0, 0, 0], [0.01] * 3)
    carriage.add_joint(name=names.RIG_X, type=mujoco.mjtJoint.mjJNT_SLIDE, axis=[1.0, 0.0, 0.0])
    carriage.add_joint(name=names.RIG_Z, type=mujoco.mjtJoint.mjJNT_SLIDE, axis=[0.0, 0.0, 1.0])
    carriage.add_site(name=names.knee_site("rig"), size=[0.015, 0, 0])
    quat = [math.cos(alpha / 2), 0.0, -math.sin(alpha / 2), 0.0]
    _add_c(spec, carriage, "rig", 1, p, slide=True, quat=quat)
    return spec
