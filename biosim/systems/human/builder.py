"""MjSpec builder of the 34-DOF human with the hip-knee orthosis and the AFO ([human34]).

Frames: world x forward, y left, z up; every body frame is world-aligned at the zero pose
(upright, legs vertical, toes forward) with its origin at its first joint's anchor. The
pelvis body's origin is the pelvis COM (Table 1's Pv frame) and carries the free joint
``pelvis``. Limb joints sit where Table 1 puts them at all theta = 0
(:func:`biosim.systems.human.params.limb_placements`); their axes are Table 1's z_i with the
OpenSim sign (:data:`biosim.systems.human.params.DH_SIGN`). A MuJoCo body with several
hinges applies them in order, so each hip, shoulder, lumbar, neck and wrist is the serial
chain the DH rows describe.

Actuation (README "Orthosis"): 4 torque motors per leg (hip flexion, adduction, rotation,
knee) with the orthosis limits; the ankle, subtalar and MTP joints are the passive
spring-loaded AFO (joint stiffness, rest 0, and damping); torque servos with stated limits on
the 20 trunk, neck and arm joints stand for the user's voluntary upper body.

Contact: heel and forefoot boxes on each hindfoot and a toe box after the MTP joint
(friction ``friction``); every other segment has a capsule that also collides with the floor
(contact group ``body``, any floor contact of it is a fall) and the hands have their own
groups. Segments never collide with each other.
"""

from __future__ import annotations

import math

import mujoco
import numpy as np

from biosim.core import spec_utils
from biosim.core.contact import ContactGroups
from biosim.errors import BuildError
from biosim.systems.human import names
from biosim.systems.human.params import (
    JOINT_RANGE_DEG,
    TRUNK_AXES,
    HumanParams,
    body_table,
    limb_placements,
    limb_tip,
    table2,
)

VARIANTS = ("orthosis",)

_SKIN = (0.85, 0.7, 0.6, 1.0)
_ORTHOSIS = (0.3, 0.45, 0.8, 1.0)
_FOOT = (0.25, 0.25, 0.3, 1.0)
_SEG_RADIUS = {"pelvis": 0.07, "torso": 0.1, "head": 0.08, "thigh": 0.06, "shank": 0.045,
               "upper_arm": 0.04, "forearm": 0.033, "hand": 0.025}  # fmt: skip


def contact_groups(params: HumanParams, variant: str) -> ContactGroups:
    """``foot_r``, ``foot_l`` (heel, forefoot, toes), ``hand_r``, ``hand_l``, ``body``."""
    groups = {names.foot_group(s): names.foot_geoms(s) for s in names.SIDES}
    groups |= {names.hand_group(s): (names.segment_geom(names.body("hand", s)),)
               for s in names.SIDES}  # fmt: skip
    others = ["pelvis", "torso", "head"] + [
        names.body(seg, s) for s in names.SIDES for seg in ("thigh", "shank", "upper_arm",
                                                               "forearm")
    ]  # fmt: skip
    groups[names.BODY_GROUP] = tuple(names.segment_geom(b) for b in others)
    return ContactGroups(
        groups=groups,
        ground=(names.FLOOR,),
        cop_groups=tuple(names.foot_group(s) for s in names.SIDES),
    )


def _hinge(body: mujoco.MjsBody, joint: str, pos, axis, p: HumanParams) -> None:
    base = joint[:-2] if joint[-2:] in ("_r", "_l") else joint
    lo, hi = JOINT_RANGE_DEG[base]
    j = body.add_joint(
        name=joint,
        type=mujoco.mjtJoint.mjJNT_HINGE,
        pos=[float(c) for c in pos],
        axis=[float(c) for c in axis],
        range=[math.radians(lo), math.radians(hi)],
        limited=mujoco.mjtLimited.mjLIMITED_TRUE,
    )
    stiff = {
        "ankle_angle": p.afo_ankle_n_m_per_rad,
        "subtalar_angle": p.afo_subtalar_n_m_per_rad,
        "mtp_angle": p.afo_mtp_n_m_per_rad,
    }
    if base in stiff:
        j.stiffness = [stiff[base], 0.0, 0.0]
        j.springref = 0.0
        j.damping = [p.afo_damping_n_m_s_per_rad, 0.0, 0.0]
    else:
        j.damping = [p.joint_damping_n_m_s_per_rad, 0.0, 0.0]


def _inertial(body: mujoco.MjsBody, p: HumanParams) -> None:
    data = body_table(p)[body.name]
    spec_utils.set_inertia(body, data.mass_kg, data.com_m, data.inertia_kg_m2)
    if data.pitch_rad:
        a = data.pitch_rad / 2.0
        body.iquat = [math.cos(a), 0.0, math.sin(a), 0.0]


def _capsule(body, name, a, b, radius, rgba, collide: bool) -> None:
    body.add_geom(
        name=name,
        type=mujoco.mjtGeom.mjGEOM_CAPSULE,
        fromto=[*map(float, a), *map(float, b)],
        size=[radius, 0, 0],
        rgba=list(rgba),
        mass=0.0,
        contype=1 if collide else 0,
        conaffinity=0,
    )


def _box(body, name, x0, x1, z_bottom, p: HumanParams) -> None:
    half_h = 0.01
    body.add_geom(
        name=name,
        type=mujoco.mjtGeom.mjGEOM_BOX,
        pos=[(x0 + x1) / 2.0, 0.0, z_bottom + half_h],
        size=[(x1 - x0) / 2.0, p.foot_width_m / 2.0, half_h],
        rgba=list(_FOOT),
        mass=0.0,
        contype=1,
        conaffinity=0,
        friction=[p.friction, 0.005, 0.0001],
    )


def _limb(parent, side: str, kind: str, base_pos: np.ndarray, p: HumanParams) -> None:
    """Add one leg (below the pelvis) or arm (below the torso); ``base_pos`` is Table 1's
    base frame (Pv or T) in the parent body's frame."""
    place = limb_placements(p, side, kind)
    segs = names.LEG_BODIES if kind == "leg" else names.ARM_BODIES
    per_body = [3, 1, 2, 1] if kind == "leg" else [3, 2, 2]
    tip = limb_tip(p, side, kind)
    k = 0
    body_origin = base_pos.copy()  # parent's frame origin offset of the next body
    parent_origin = np.zeros(3)  # in base coordinates
    for seg, n in zip(segs, per_body, strict=True):
        anchor = place[k].anchor_m
        body = parent.add_body(name=names.body(seg, side), pos=list(map(float, (
            anchor - parent_origin + (body_origin if k == 0 else 0.0)))))  # fmt: skip
        for j in place[k : k + n]:
            _hinge(body, j.name, j.anchor_m - anchor, j.axis, p)
        _inertial(body, p)
        nxt = place[k + n].anchor_m if k + n < len(place) else tip
        rgba = _ORTHOSIS if kind == "leg" else _SKIN
        if seg == "foot":
            _foot_geoms(body, side, nxt - anchor, p)
        elif seg == "toes":
            body.add_site(name=names.toe_tip(side), pos=list(map(float, tip - anchor)),
                          size=[0.008, 0, 0])  # fmt: skip
            _box(body, names.toe_pad(side), 0.0, float(tip[0] - anchor[0]), -p.mtp_height_m, p)
        else:
            _capsule(body, names.segment_geom(body.name), (0, 0, 0), nxt - anchor,
                     _SEG_RADIUS[seg], rgba, collide=True)  # fmt: skip
        parent, parent_origin, k = body, anchor, k + n


def _foot_geoms(body, side: str, mtp: np.ndarray, p: HumanParams) -> None:
    sole = -p.ankle_height_m
    heel = -p.heel_length_m
    mid = 0.5 * (heel + float(mtp[0]))
    _box(body, names.heel(side), heel, mid, sole, p)
    _box(body, names.forefoot(side), mid, float(mtp[0]), sole, p)
    body.add_site(name=names.heel_site(side), pos=[heel, 0.0, sole], size=[0.008, 0, 0])
    _capsule(body, f"{body.name}_bone", (0, 0, 0), mtp, 0.02, _FOOT, collide=False)


def build(params: HumanParams, variant: str = "orthosis") -> mujoco.MjSpec:
    """Build the human with the orthosis.

    Args:
        params: model parameters (SI).
        variant: ``orthosis`` (4 motors per leg, passive AFO, upper-body servos).

    Returns:
        An uncompiled spec; sim options are set by the runner.

    Raises:
        BuildError: unknown variant.
    """
    if variant not in VARIANTS:
        raise BuildError(f"human: unknown variant {variant!r}; expected one of {VARIANTS}")
    p = params
    t = table2()
    spec = spec_utils.new_spec(names.MODEL, gravity=(0.0, 0.0, -p.gravity_m_per_s2))
    spec_utils.add_light(spec, (0.0, -2.0, 4.0))
    floor = spec_utils.add_floor(spec, size=20.0, friction=p.friction, name=names.FLOOR)
    floor.contype = 0
    floor.conaffinity = 1 if p.floor_contact else 0

    pelvis = spec.worldbody.add_body(name="pelvis", pos=[0.0, 0.0, p.standing_pelvis_height_m])
    pelvis.add_freejoint(name=names.ROOT)
    _inertial(pelvis, p)
    hips = [np.array([p.hip_offset_x_m, s * p.hip_offset_y_m, p.hip_offset_z_m]) for s in (-1, 1)]
    _capsule(pelvis, names.segment_geom("pelvis"), hips[0], hips[1], _SEG_RADIUS["pelvis"],
             _ORTHOSIS, collide=True)  # fmt: skip
    for s in names.SIDES:
        _limb(pelvis, s, "leg", np.zeros(3), p)
    lumbar = np.array([0.0, 0.0, p.lumbar_above_pelvis_com_m])
    torso = pelvis.add_body(name="torso", pos=list(lumbar))
    for j in names.LUMBAR:
        _hinge(torso, j, (0, 0, 0), TRUNK_AXES[j], p)
    _inertial(torso, p)
    neck = np.array([0.0, 0.0, t["Thorax_Abdomen"].length_m])
    _capsule(torso, names.segment_geom("torso"), (0, 0, 0.08), neck - [0, 0, 0.08],
             _SEG_RADIUS["torso"], _SKIN, collide=True)  # fmt: skip
    head = torso.add_body(name="head", pos=list(neck))
    for j in names.NECK:
        _hinge(head, j, (0, 0, 0), TRUNK_AXES[j], p)
    _inertial(head, p)
    _capsule(head, names.segment_geom("head"), (0, 0, 0.07), (0, 0, t["Skull"].length_m - 0.08),
             _SEG_RADIUS["head"], _SKIN, collide=True)  # fmt: skip
    t_frame = np.array([0.0, 0.0, t["Thorax_Abdomen"].com_m])  # Table 1's T in torso coords
    for s in names.SIDES:
        _limb(torso, s, "arm", t_frame, p)

    for s in names.SIDES:
        for j in names.orthosis_joints(s):
            lim = p.torque_limit(j)
            spec_utils.add_joint_motor(
                spec, names.motor(j), j, -lim, lim, f"human.builder: orthosis motor at {j}"
            )
    for j in names.UPPER_BODY_JOINTS:
        lim = p.torque_limit(j)
        spec_utils.add_joint_motor(
            spec, names.servo(j), j, -lim, lim, f"human.builder: upper-body servo at {j}"
        )
    if p.walk_aids:
        _walk_aids(spec, p)
    return spec


#: Assisted-walking motors on the pelvis free joint: name -> (free-joint DOF, limit field).
#: The free joint's translations are world axes; its rotations are the pelvis body axes.
WALK_AID_DOFS = {
    names.HARNESS: (2, "harness_force_limit_n"),
    names.stabiliser("y"): (1, "stabiliser_force_limit_n"),
    names.stabiliser("roll"): (3, "stabiliser_torque_limit_n_m"),
    names.stabiliser("pitch"): (4, "stabiliser_torque_limit_n_m"),
    names.stabiliser("yaw"): (5, "stabiliser_torque_limit_n_m"),
}


#: Drawn harness (visual only): strap half-spacing and spreader-bar height above the pelvis
#: COM (m, choice: outside the trunk, above the head).
HARNESS_DRAWN_HALF_WIDTH_M = 0.22
HARNESS_DRAWN_HEIGHT_M = 0.95
_HARNESS = (0.9, 0.6, 0.1, 1.0)


def _walk_aids(spec: mujoco.MjSpec, p: HumanParams) -> None:
    """The body-weight-support harness (lift only, 0..limit) and the pelvis stabiliser
    (README "Assisted walking"): motors with a 6-vector gear on the pelvis free joint."""
    for name, (dof, field) in WALK_AID_DOFS.items():
        lim = float(getattr(p, field))
        gear = [0.0] * 6
        gear[dof] = 1.0
        lo = 0.0 if name == names.HARNESS else -lim
        spec.add_actuator(
            name=name,
            target=names.ROOT,
            trntype=mujoco.mjtTrn.mjTRN_JOINT,
            gear=gear,
            ctrlrange=[lo, lim],
            ctrllimited=True,
            forcerange=[lo, lim],
            forcelimited=True,
        ).info = f"human.builder: walking aid on the pelvis free joint, DOF {dof}"
    # Drawn only (no mass, no contact): two harness straps from the pelvis sides up to an
    # overhead spreader bar, the frame the harness and the stabiliser stand for.
    pelvis = spec.body(names.ROOT)
    top = HARNESS_DRAWN_HEIGHT_M
    for k, y in enumerate((-HARNESS_DRAWN_HALF_WIDTH_M, HARNESS_DRAWN_HALF_WIDTH_M)):
        _capsule(pelvis, f"harness_strap_{k}", (0.0, y, 0.0), (0.0, y, top), 0.008, _HARNESS,
                 collide=False)  # fmt: skip
    _capsule(pelvis, "harness_spreader", (0.0, -HARNESS_DRAWN_HALF_WIDTH_M, top),
             (0.0, HARNESS_DRAWN_HALF_WIDTH_M, top), 0.02, _HARNESS, collide=False)  # fmt: skip
