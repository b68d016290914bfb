"""MjSpec builder of the children's 16-joint lower-body chain ([child] Sec. III, Eqs. 23-24).

Frame: x forward, y left, z up; metres (the paper prints mm). At all joint angles 0 the child
stands upright with both feet flat. The chain is the paper's open chain O_T -> A -> ... -> P
-> R, fixed at the left foot: the toe link O_T -> A (L_O1) is part of the ground and the first
body under ``<worldbody>`` (``foot_l``) carries joint A. (A chain hanging from a *jointless*
welded body gives spurious ``cfrc_int`` in MuJoCo, so the first body must carry a joint.)

Every body's frame is world-aligned at q = 0 with its origin at its own joint; each joint
point follows the previous one by the paper's segment vector
(:func:`biosim.systems.child.params.chain_offsets_m`). Joint axes and their signs:
:data:`biosim.systems.child.params.AXES` (mapping A..P in :mod:`biosim.systems.child.names`).

Actuation: one hinge motor on each of the six sagittal joints (hip, knee, ankle of both
legs), torque limit ``motor_limit_n_m``; the other ten joints have none. In the prescribed
playback the motors' least-squares forces are the sagittal inverse-dynamics moments, and
what the ten unactuated joints must carry (they are held at 0) is ``qfrc_residual``.

Joint ranges (:data:`biosim.systems.child.params.JOINT_RANGE_DEG`, choice) matter only in
forward runs; the playback stays inside them, so no limit constraint is active in it.

No contacts: the left foot is fixed by the chain itself (the paper's kinematic and inverse
study) and the right foot never touches anything; the floor is drawn only.
"""

from __future__ import annotations

import math

import mujoco

from biosim.core import spec_utils
from biosim.errors import BuildError
from biosim.systems.child import names
from biosim.systems.child.params import (
    AXES,
    JOINT_RANGE_DEG,
    ChildParams,
    body_table,
    chain_offsets_m,
)

VARIANTS = ("fixed_foot",)

_LEFT = (0.25, 0.5, 0.85, 1.0)
_RIGHT = (0.85, 0.45, 0.25, 1.0)
_TRUNK = (0.45, 0.7, 0.45, 1.0)


def _colour(i: int) -> tuple[float, ...]:
    if i < 7:
        return _LEFT
    if i == 7:
        return _TRUNK
    return _RIGHT


def build(params: ChildParams, variant: str = "fixed_foot") -> mujoco.MjSpec:
    """Build the chain.

    Args:
        params: chain parameters (SI).
        variant: ``fixed_foot`` (the left foot fixed to the ground, the paper's study).

    Returns:
        An uncompiled spec; sim options are set by the runner.

    Raises:
        BuildError: unknown variant.
    """
    if variant not in VARIANTS:
        raise BuildError(f"child: unknown variant {variant!r}; expected one of {VARIANTS}")
    p = params
    spec = spec_utils.new_spec(names.MODEL, gravity=(0.0, 0.0, -p.gravity_m_per_s2))
    spec.option.disableflags |= int(mujoco.mjtDisableBit.mjDSBL_CONTACT)
    spec_utils.add_light(spec, (0.0, -2.0, 3.0))
    floor = spec_utils.add_floor(spec, size=3.0, name=names.FLOOR)
    floor.contype = 0
    floor.conaffinity = 0

    offsets = chain_offsets_m(p)
    table = body_table(p)
    spec.worldbody.add_site(
        name=names.TOE_TIP_L, pos=[0.0, p.length_m("L_8") / 2.0, 0.0], size=[0.006, 0, 0]
    )
    parent = spec.worldbody
    for i, (jname, bname) in enumerate(zip(names.JOINTS, names.BODIES, strict=True)):
        data = table[i]
        body = parent.add_body(name=bname, pos=list(offsets[i]))
        lo, hi = JOINT_RANGE_DEG[jname[:-2]]
        body.add_joint(
            name=jname,
            type=mujoco.mjtJoint.mjJNT_HINGE,
            axis=list(AXES[i]),
            range=[math.radians(lo), math.radians(hi)],
            limited=mujoco.mjtLimited.mjLIMITED_TRUE,
        )
        spec_utils.set_inertia(body, data.mass_kg, data.com_m, data.inertia_kg_m2)
        if data.axis_angle_y_rad:
            a = data.axis_angle_y_rad / 2.0
            body.iquat = [math.cos(a), 0.0, math.sin(a), 0.0]
        # The link to the next joint (or to the toe tip R): drawn, massless.
        nxt = offsets[i + 1]
        if float(sum(c * c for c in nxt)) > 0:
            body.add_geom(
                name=f"{bname}_link",
                type=mujoco.mjtGeom.mjGEOM_CAPSULE,
                fromto=[0.0, 0.0, 0.0, *[float(c) for c in nxt]],
                size=[0.02 if bname == "pelvis" else 0.012, 0, 0],
                rgba=list(_colour(i)),
                mass=0.0,
                contype=0,
                conaffinity=0,
            )
        body.add_site(name=names.end_site(bname), pos=list(nxt), size=[0.006, 0, 0])
        parent = body
    pelvis = spec.body("pelvis")
    hat = table[names.BODIES.index("pelvis")]
    pelvis.add_site(name=names.HAT_COM, pos=list(hat.com_m), size=[0.03, 0, 0])
    spec.body("toes_r").add_site(name=names.TOE_TIP_R, pos=list(offsets[-1]), size=[0.006, 0, 0])
    for leg in ("l", "r"):
        for jname in names.sagittal(leg):
            spec.add_actuator(
                name=names.motor(jname),
                target=jname,
                trntype=mujoco.mjtTrn.mjTRN_JOINT,
                ctrlrange=[-p.motor_limit_n_m, p.motor_limit_n_m],
                ctrllimited=True,
            ).info = f"child.builder: sagittal moment at {jname} (inverse dynamics)"
    return spec
