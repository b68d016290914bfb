"""MjSpec builder of the variable-length link.

Frame: x forward, z up; the link swings in the x-z plane about the hinge axis (0, -1, 0), so
theta > 0 moves the far end toward +x. theta is measured from the downward vertical; the
paper's phi (from +x, counter-clockwise) is theta - pi/2.

Deformable variant (the paper's link, 2 DOF: theta and l). MuJoCo cannot place a body at a
fixed *fraction* of a varying length, so the length is carried by two slides tied by an
equality (choice; see README "Model"); the recipe is the shared
:func:`biosim.common.segments.add_variable_length_segment`::

    world --link_hinge--> link (marker mass at A)
                           |-- link_com_slide --> link_com  (m, I; at n*l0 + s)
                           '-- link_slide -----> link_end  (marker mass; at l0 + dl, site link_tip)
    equality: dl = s / n   (so the COM stays at n*l, [exo12] Eq. 14)

The spring and damper sit on the COM slide, stiffness k/n^2 and damping c/n^2, which is
exactly 1/2 k (l - l0)^2 and c l'; on the nearly massless end slide they make the system stiff
enough to diverge.

Rigid variant: one body, m and I at n*l0, no slide (the paper's Eqs. 19-21 case).
"""

from __future__ import annotations

import mujoco

from biosim.common.segments import (
    TINY_INERTIA,
    SegmentNames,
    SegmentSpec,
    add_variable_length_segment,
)
from biosim.core import spec_utils
from biosim.errors import BuildError
from biosim.systems.link import names
from biosim.systems.link.params import LinkParams

VARIANTS = ("deformable", "rigid")

_HINGE_AXIS = [0.0, -1.0, 0.0]
_DOWN = [0.0, 0.0, -1.0]
_TINY_INERTIA = TINY_INERTIA  # kg m^2 of the marker bodies; enters the reference equations too

SEGMENT_NAMES = SegmentNames(
    body=names.LINK,
    hinge=names.HINGE,
    com_body=names.LINK_COM,
    com_slide=names.COM_SLIDE,
    end_body=names.LINK_END,
    slide=names.SLIDE,
    coupling=names.LENGTH_COUPLING,
    tip_site=names.TIP,
    pivot_site=names.PIVOT,
)


def segment_spec(p: LinkParams) -> SegmentSpec:
    """The link's parameters as the shared segment recipe's (SI)."""
    return SegmentSpec(
        rest_length_m=p.rest_length_m,
        com_ratio=p.com_ratio,
        mass_kg=p.mass_kg,
        inertia_com_kg_m2=p.inertia_com_kg_m2,
        stiffness_n_per_m=p.stiffness_n_per_m,
        damping_n_s_per_m=p.length_damping_n_s_per_m,
        end_mass_kg=p.end_mass_kg,
        body_mass_kg=p.link_body_mass_kg,
        coupling_timeconst_s=p.coupling_timeconst_s,
        hinge_damping_n_m_s_per_rad=p.hinge_damping_n_m_s_per_rad,
    )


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
    # Energy is part of the physics checks ([exo12] Eq. 16 plus the spring's 1/2 k (l - l0)^2).
    spec.option.enableflags |= int(mujoco.mjtEnableBit.mjENBL_ENERGY)
    spec_utils.add_light(spec, (0.0, -1.0, 3.0))
    spec_utils.add_floor(spec, size=3.0)

    spec.worldbody.add_geom(
        name=names.PIVOT_MOUNT,
        type=mujoco.mjtGeom.mjGEOM_BOX,
        pos=[0.0, 0.0, p.pivot_height_m + 0.04],
        size=[0.12, 0.06, 0.02],
        rgba=[0.4, 0.4, 0.45, 1],
        contype=0,
        conaffinity=0,
    )
    add_variable_length_segment(
        spec,
        spec.worldbody,
        SEGMENT_NAMES,
        segment_spec(p),
        deformable=variant == "deformable",
        pos=[0.0, 0.0, p.pivot_height_m],
        hinge_axis=_HINGE_AXIS,
        direction=_DOWN,
    )

    lim = p.max_hinge_torque_n_m
    spec_utils.add_joint_motor(
        spec, names.HINGE_MOTOR, names.HINGE, -lim, lim, "link.builder: pole moment M"
    )
    return spec
