"""MjSpec builder of the variable-length link.

Frame: x forward, z up; the link swings in the x-z plane about the hinge axis (0, -1, 0), so
theta > 0 moves the far end toward +x. theta is measured from the downward vertical; the
paper's phi (from +x, counter-clockwise) is theta - pi/2.

Deformable variant (the paper's link, 2 DOF: theta and l). MuJoCo cannot place a body at a
fixed *fraction* of a varying length, so the length is carried by two slides tied by an
equality (SYSTEMS.md 2.7)::

    world --link_hinge--> link (marker mass at A)
                           |-- link_com_slide --> link_com  (m, I; at n*l0 + s)
                           '-- link_slide -----> link_end  (marker mass; at l0 + dl, site link_tip)
    equality: dl = s / n   (so the COM stays at n*l, 001 Eq. 14)

The spring and damper sit on the COM slide, stiffness k/n^2 and damping c/n^2, which is
exactly 1/2 k (l - l0)^2 and c l'; on the nearly massless end slide they make the system stiff
enough to diverge.

Rigid variant: one body, m and I at n*l0, no slide (the paper's Eqs. 19-21 case).
"""

from __future__ import annotations

import mujoco

from biosim.core import spec_utils
from biosim.errors import BuildError
from biosim.systems.link import names
from biosim.systems.link.params import LinkParams

VARIANTS = ("deformable", "rigid")

_HINGE_AXIS = [0.0, -1.0, 0.0]
_DOWN = [0.0, 0.0, -1.0]
_TINY_INERTIA = 1e-9  # kg m^2 of the marker bodies; enters the reference equations too


def build(params: LinkParams, variant: str = "deformable") -> mujoco.MjSpec:
    """Build the link model.

    Args:
        params: link parameters (SI).
        variant: ``deformable`` (hinge + spring-loaded length) or ``rigid``.

    Returns:
        An uncompiled spec; sim options (timestep, integrator) are set by the runner.

    Raises:
        BuildError: unknown variant.
    """
    if variant not in VARIANTS:
        raise BuildError(f"link: unknown variant {variant!r}; expected one of {VARIANTS}")
    p = params
    spec = spec_utils.new_spec(names.MODEL, gravity=(0.0, 0.0, -p.gravity_m_per_s2))
    # Energy is part of the physics checks (001 Eq. 16 plus the spring's 1/2 k (l - l0)^2).
    spec.option.enableflags |= int(mujoco.mjtEnableBit.mjENBL_ENERGY)
    spec_utils.add_light(spec, (0.0, -1.0, 3.0))
    spec_utils.add_floor(spec, size=3.0)

    l0, n, r = p.rest_length_m, p.com_ratio, 0.03
    top = [0.0, 0.0, p.pivot_height_m]
    spec.worldbody.add_geom(
        name="pivot_mount",
        type=mujoco.mjtGeom.mjGEOM_BOX,
        pos=[0.0, 0.0, p.pivot_height_m + 0.04],
        size=[0.12, 0.06, 0.02],
        rgba=[0.4, 0.4, 0.45, 1],
        contype=0,
        conaffinity=0,
    )
    link = spec.worldbody.add_body(name=names.LINK, pos=top)
    link.info = "link.builder: hinge body at the pole A"
    hinge = link.add_joint(
        name=names.HINGE,
        type=mujoco.mjtJoint.mjJNT_HINGE,
        axis=_HINGE_AXIS,
        damping=p.hinge_damping_n_m_s_per_rad,
    )
    hinge.info = "link.builder: pole hinge, theta from the downward vertical"
    link.add_site(name=names.PIVOT, size=[0.015, 0, 0], rgba=[0.9, 0.9, 0.2, 1])
    _visual_capsule(link, "link_upper_geom", 0.0, -(n if variant == "deformable" else 1.0) * l0, r)

    if variant == "rigid":
        spec_utils.set_inertia(link, p.mass_kg, [0, 0, -n * l0], _inertia(p.inertia_com_kg_m2))
        link.add_site(name=names.TIP, pos=[0, 0, -l0], size=[0.012, 0, 0], rgba=[1, 0.3, 0.2, 1])
    else:
        spec_utils.set_inertia(link, p.link_body_mass_kg, [0, 0, 0], _inertia(_TINY_INERTIA))
        com = link.add_body(name=names.LINK_COM, pos=[0, 0, -n * l0])
        spec_utils.set_inertia(com, p.mass_kg, [0, 0, 0], _inertia(p.inertia_com_kg_m2))
        com_slide = com.add_joint(
            name=names.COM_SLIDE,
            type=mujoco.mjtJoint.mjJNT_SLIDE,
            axis=_DOWN,
            stiffness=[p.stiffness_n_per_m / n**2, 0.0, 0.0],
            springref=0.0,
            damping=p.length_damping_n_s_per_m / n**2,
        )
        com_slide.info = "link.builder: COM slide s = n (l - l0), spring k/n^2"
        com.add_geom(
            name="link_com_geom",
            type=mujoco.mjtGeom.mjGEOM_SPHERE,
            size=[1.6 * r, 0, 0],
            rgba=[0.85, 0.45, 0.2, 1],
            contype=0,
            conaffinity=0,
        )
        end = link.add_body(name=names.LINK_END, pos=[0, 0, -l0])
        spec_utils.set_inertia(end, p.end_mass_kg, [0, 0, 0], _inertia(_TINY_INERTIA))
        slide = end.add_joint(name=names.SLIDE, type=mujoco.mjtJoint.mjJNT_SLIDE, axis=_DOWN)
        slide.info = "link.builder: length change dl = l - l0"
        end.add_site(name=names.TIP, size=[0.012, 0, 0], rgba=[1, 0.3, 0.2, 1])
        # Telescoping lower part, drawn from the end back toward the COM.
        _visual_capsule(end, "link_lower_geom", 0.0, (1.0 - n) * l0, 0.75 * r)
        eq = spec.add_equality(
            name=names.LENGTH_COUPLING,
            type=mujoco.mjtEq.mjEQ_JOINT,
            name1=names.SLIDE,
            name2=names.COM_SLIDE,
            data=[0.0, 1.0 / n, 0.0, 0.0, 0.0] + [0.0] * 7,
            solref=[p.coupling_timeconst_s, 1.0],
            # Impedance 0.99 (MuJoCo's default is 0.9-0.95): the coupling then sags under the
            # end's free-fall acceleration by g tc^2 (1-d) d ~ 1e-7 m instead of ~1e-6 m.
            solimp=[0.99, 0.99, 0.001, 0.5, 2.0],
        )
        eq.info = "link.builder: COM at n*l: dl = s / n"

    spec.add_actuator(
        name=names.HINGE_MOTOR,
        target=names.HINGE,
        trntype=mujoco.mjtTrn.mjTRN_JOINT,
        ctrlrange=[-p.max_hinge_torque_n_m, p.max_hinge_torque_n_m],
        ctrllimited=True,
    ).info = "link.builder: pole moment M"
    return spec


def _inertia(i: float) -> list[float]:
    # Only the component about the hinge axis matters in planar motion; the others are set
    # equal so the body is a valid rigid body.
    return [i, i, i]


def _visual_capsule(body: mujoco.MjsBody, name: str, z_from: float, z_to: float, r: float) -> None:
    """A display-only capsule along the body's z axis (no mass, no contact)."""
    body.add_geom(
        name=name,
        type=mujoco.mjtGeom.mjGEOM_CAPSULE,
        fromto=[0, 0, z_from, 0, 0, z_to],
        size=[r, 0, 0],
        rgba=[0.3, 0.55, 0.8, 1],
        contype=0,
        conaffinity=0,
        density=0,
    )
