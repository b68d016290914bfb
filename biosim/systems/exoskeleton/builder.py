"""MjSpec builder of the twelve-link exoskeleton ([exo12] Fig. 4).

Sagittal plane x (forward) - z (up); every hinge axis is (0, -1, 0), so a positive hinge
angle turns a link counter-clockwise from +x toward +z, the paper's phi convention
([exo12] Eq. 2). Every link body's frame is aligned with its parent's at zero hinge angle and
the link runs along its local +x, so the absolute direction of a link is the sum of the
hinges from the root (:func:`biosim.systems.exoskeleton.reference.absolute_angles`).

Tree (MuJoCo parents)::

    world --phi1 (toe O1, a two-sided pin)--> foot_s --phi2--> shank_s --phi3--> thigh_s
    hip C (end of thigh_s) --phi4--> thigh_w --phi5--> shank_w --phi6--> foot_w
                           --phi7--> body_1 --phi8--> upper_arm_1 --phi9--> forearm_1
                           --phi12-> body_2 --phi10-> upper_arm_2 --phi11-> forearm_2
    (the arms hang from the bodies' ends G1 = D1 and G2 = D2, the shoulders)

Each link is :func:`biosim.common.segments.add_variable_length_segment`: in the ``deformable``
variant a hinge, a length slide ``len<i>`` and a COM slide tied by an equality (24
independent DOF: nv = 36, 12 equalities); in ``rigid`` one body per link (nv = 12). The swing
links 4-6 are built from the hip down, so their COM sits at (1 - n_i) l_i from their MuJoCo
joint. There is no ground contact: the support toe is pinned, the swing leg is free
([exo12] Sec. III); the floor is drawn only.
"""

from __future__ import annotations

import mujoco
import numpy as np

from biosim.common.segments import SegmentNames, SegmentSpec, add_variable_length_segment
from biosim.core import spec_utils
from biosim.errors import BuildError
from biosim.systems.exoskeleton import names
from biosim.systems.exoskeleton.params import ExoParams, link_table

VARIANTS = ("deformable", "rigid")

_HINGE_AXIS = (0.0, -1.0, 0.0)
_ALONG_X = (1.0, 0.0, 0.0)
#: Build order: every parent before its children.
_ORDER = (1, 2, 3, 4, 5, 6, 7, 8, 9, 12, 10, 11)
_PARENT = {1: 0, 2: 1, 3: 2, 4: 3, 5: 4, 6: 5, 7: 3, 8: 7, 9: 8, 10: 12, 11: 10, 12: 3}
_COLOURS = {
    "support": (0.25, 0.5, 0.85, 1.0),
    "swing": (0.85, 0.45, 0.25, 1.0),
    "body": (0.45, 0.7, 0.45, 1.0),
    "arm": (0.7, 0.55, 0.8, 1.0),
}


def _colour(i: int) -> tuple[float, ...]:
    if i <= 3:
        return _COLOURS["support"]
    if i <= 6:
        return _COLOURS["swing"]
    if i in (7, 12):
        return _COLOURS["body"]
    return _COLOURS["arm"]


def segment_names(i: int) -> SegmentNames:
    """MJCF names of link ``i``'s elements."""
    return SegmentNames(
        body=names.body(i),
        hinge=names.hinge(i),
        com_body=names.com_body(i),
        com_slide=names.com_slide(i),
        end_body=names.end_body(i),
        slide=names.length_slide(i),
        coupling=names.coupling(i),
        tip_site=names.end_site(i),
        pivot_site=names.start_site(i),
    )


def build(params: ExoParams, variant: str = "deformable") -> mujoco.MjSpec:
    """Build the twelve-link mechanism.

    Args:
        params: mechanism parameters (SI).
        variant: ``deformable`` (variable-length links) or ``rigid``.

    Returns:
        An uncompiled spec; sim options are set by the runner.

    Raises:
        BuildError: unknown variant.
    """
    if variant not in VARIANTS:
        raise BuildError(f"exoskeleton: unknown variant {variant!r}; expected one of {VARIANTS}")
    p = params
    spec = spec_utils.new_spec(names.MODEL, gravity=(0.0, 0.0, -p.gravity_m_per_s2))
    # Energy is part of the physics checks (conservation of the unforced, undamped chain).
    spec.option.enableflags |= int(mujoco.mjtEnableBit.mjENBL_ENERGY)
    # No contacts anywhere: the support toe is a pin and the swing leg is free ([exo12] III).
    spec.option.disableflags |= int(mujoco.mjtDisableBit.mjDSBL_CONTACT)
    spec_utils.add_light(spec, (0.5, -2.0, 3.0))
    floor = spec_utils.add_floor(spec, size=5.0, name=names.FLOOR)
    floor.contype = 0
    floor.conaffinity = 0

    table = {link.index: link for link in link_table(p)}
    deformable = variant == "deformable"
    attach: dict[int, tuple[mujoco.MjsBody, tuple[float, ...]]] = {0: (spec.worldbody, (0, 0, 0))}
    for i in _ORDER:
        link = table[i]
        parent, pos = attach[_PARENT[i]]
        seg = add_variable_length_segment(
            spec,
            parent,
            segment_names(i),
            SegmentSpec(
                rest_length_m=link.rest_length_m,
                com_ratio=link.n_mujoco,
                mass_kg=link.mass_kg,
                inertia_com_kg_m2=link.inertia_com_kg_m2,
                stiffness_n_per_m=link.stiffness_n_per_m,
                damping_n_s_per_m=link.damping_n_s_per_m,
                end_mass_kg=p.end_mass_kg,
                coupling_timeconst_s=p.coupling_timeconst_s,
                coupling_dampratio=p.coupling_dampratio,
                coupling_impedance=p.coupling_impedance,
            ),
            deformable=deformable,
            pos=list(pos),
            hinge_axis=_HINGE_AXIS,
            direction=_ALONG_X,
            radius_m=0.025 if i in (7, 12) else 0.018,
            rgba=_colour(i),
        )
        attach[i] = (seg.distal, seg.distal_pos)
    # Motors in the paper's link order (ctrl[i - 1] is M_i), after the tree is built.
    for i in range(1, 13):
        lim = p.motor_limits_n_m[i - 1]
        spec_utils.add_joint_motor(
            spec,
            names.motor(i),
            names.hinge(i),
            -lim,
            lim,
            f"exoskeleton.builder: control moment M{i} ([exo12] Eq. 39)",
        )
    return spec


def hinge_qpos(model: mujoco.MjModel) -> np.ndarray:
    """qpos addresses of hinges 1..12 in the paper's link order (the tree order, arms of body 2
    after body 2, is not)."""
    return np.array([model.joint(names.hinge(i)).qposadr[0] for i in range(1, 13)])


def hinge_dofs(model: mujoco.MjModel) -> np.ndarray:
    """dof addresses of hinges 1..12 in the paper's link order."""
    return np.array([model.joint(names.hinge(i)).dofadr[0] for i in range(1, 13)])
