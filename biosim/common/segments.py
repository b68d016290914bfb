"""Reusable segment builders shared by body systems.

:func:`add_variable_length_segment` is the variable-length link of [exo12] Sec. II.B as one
MjSpec recipe, used once by the ``link`` system and twelve times by the exoskeleton. MuJoCo
cannot place a body at a fixed *fraction* of a varying length, so the length is carried by
two slides tied by an equality::

    parent --hinge--> seg (marker mass at the proximal end A)
                       |-- com_slide --> seg_com (m, I; at n*l0 + s along the segment)
                       '-- slide -----> seg_end (marker mass; at l0 + dl; the next segment
                                                  attaches here)
    equality: dl = s / n   (so the COM stays at n*l, [exo12] Eq. 14)

The spring and damper sit on the COM slide, stiffness k/n^2 and damping c/n^2, which is
exactly 1/2 k (l - l0)^2 and c l' in the length coordinate; on the nearly massless end slide
they would make the system stiff enough to diverge. The ``rigid`` form is one body with m and
I at n*l0 and no slide ([exo12] Eqs. 19-21).

Chains: the next segment hangs from ``distal`` (the end body), so the end slide then carries
the whole chain below through the soft equality. Two things follow (tested on a two-segment
chain in ``tests/common/test_segments.py``): the end marker of a load-carrying segment must
be a real mass (1e-5 kg diverges at once under a 3.5 kg chain; 1e-2 kg is stable), and the
equality sags under load by roughly (load / stiffness-like constraint gain), which scales with
``coupling_timeconst_s``^2: at 1e-3 s the static stretch of the upper segment is 1 % long, at
2e-4 s (two 1e-4 s steps) 0.04 %.
"""

from __future__ import annotations

import dataclasses
from collections.abc import Sequence

import mujoco

from biosim.core import spec_utils
from biosim.errors import BuildError

#: Marker-body inertia (kg m^2): MuJoCo rejects massless moving bodies; it enters the
#: reference equations of the tests too.
TINY_INERTIA = 1e-9


@dataclasses.dataclass(frozen=True)
class SegmentNames:
    """MJCF names of one variable-length segment (a system's ``names.py`` supplies them)."""

    body: str  # hinge body at the proximal end A
    hinge: str
    com_body: str  # body carrying m and I (deformable only)
    com_slide: str
    end_body: str  # distal end B (deformable only)
    slide: str
    coupling: str  # equality slide = com_slide / n
    tip_site: str  # site at the distal end B
    pivot_site: str = ""  # optional site at the proximal end A (none when empty)


@dataclasses.dataclass(frozen=True)
class SegmentSpec:
    """Mechanical parameters of one segment (SI).

    Attributes:
        rest_length_m: l0.
        com_ratio: n, COM at n*l from the proximal end (0 < n < 1).
        mass_kg, inertia_com_kg_m2: m and I about the COM (about the hinge axis).
        stiffness_n_per_m, damping_n_s_per_m: k and c on the length l.
        end_mass_kg, body_mass_kg: marker masses of the distal end and the hinge body.
        coupling_timeconst_s: solref time constant of the equality (> 2 timesteps).
        hinge_damping_n_m_s_per_rad: viscous damping of the hinge.
        coupling_dampratio: solref damping ratio of the equality. 1 (MuJoCo's default) is
            critically damped and dissipates energy while the coupling is violated; a small
            value makes the coupling nearly conservative (measured in the exoskeleton tests).
        coupling_impedance: solimp d0 = dwidth of the equality (0 < d < 1): the closer to 1,
            the smaller the violation under load and the energy its damping dissipates.
    """

    rest_length_m: float
    com_ratio: float
    mass_kg: float
    inertia_com_kg_m2: float
    stiffness_n_per_m: float = 0.0
    damping_n_s_per_m: float = 0.0
    end_mass_kg: float = 1e-5
    body_mass_kg: float = 1e-4
    coupling_timeconst_s: float = 1e-3
    hinge_damping_n_m_s_per_rad: float = 0.0
    coupling_dampratio: float = 1.0
    coupling_impedance: float = 0.99


@dataclasses.dataclass(frozen=True)
class Segment:
    """The elements one call added.

    The next segment attaches to ``distal`` at ``distal_pos`` (in ``distal``'s frame): the
    end body's origin for a deformable segment, l0 along the segment for a rigid one.
    """

    body: mujoco.MjsBody
    hinge: mujoco.MjsJoint
    distal: mujoco.MjsBody
    com_body: mujoco.MjsBody
    distal_pos: tuple[float, float, float] = (0.0, 0.0, 0.0)


def add_variable_length_segment(
    spec: mujoco.MjSpec,
    parent: mujoco.MjsBody,
    names: SegmentNames,
    seg: SegmentSpec,
    *,
    deformable: bool = True,
    pos: Sequence[float] = (0.0, 0.0, 0.0),
    hinge_axis: Sequence[float] = (0.0, -1.0, 0.0),
    direction: Sequence[float] = (0.0, 0.0, -1.0),
    radius_m: float = 0.03,
    rgba: Sequence[float] = (0.3, 0.55, 0.8, 1.0),
) -> Segment:
    """Add one hinge + variable-length segment to ``parent`` (see the module docstring).

    Args:
        spec: the spec (the equality is added to it).
        parent: body the hinge hangs from.
        names: MJCF names of the segment's elements.
        seg: its mechanical parameters.
        deformable: ``False`` builds the rigid segment (no slides, no equality).
        pos: hinge position in ``parent``'s frame (m).
        hinge_axis: hinge axis in the segment frame.
        direction: unit vector from A to B in the segment frame (only the signs of axis-
            aligned directions are supported: the geometry is written along it).
        radius_m: drawn capsule radius (display only).
        rgba: capsule colour.

    Returns:
        The added elements.

    Raises:
        BuildError: n outside (0, 1) or a non-positive length or mass.
    """
    n, l0 = seg.com_ratio, seg.rest_length_m
    if not 0.0 < n < 1.0 or l0 <= 0 or seg.mass_kg <= 0:
        raise BuildError(
            f"segment '{names.body}': need 0 < n < 1, l0 > 0, m > 0 "
            f"(got n={n}, l0={l0}, m={seg.mass_kg})"
        )
    d = [float(x) for x in direction]
    # A point at distance s along A->B (+ 0.0 turns -0.0 into 0.0 for clean MJCF).
    along = lambda s: [s * x + 0.0 for x in d]  # noqa: E731
    body = parent.add_body(name=names.body, pos=list(pos))
    body.info = f"segments: hinge body '{names.body}' at the proximal end A"
    hinge = body.add_joint(
        name=names.hinge,
        type=mujoco.mjtJoint.mjJNT_HINGE,
        axis=list(hinge_axis),
        damping=seg.hinge_damping_n_m_s_per_rad,
    )
    hinge.info = f"segments: hinge '{names.hinge}'"
    if names.pivot_site:
        body.add_site(name=names.pivot_site, size=[0.015, 0, 0], rgba=[0.9, 0.9, 0.2, 1])
    upper_to = n if deformable else 1.0
    _visual_capsule(body, f"{names.body}_upper_geom", 0.0, upper_to, l0, d, radius_m, rgba)

    if not deformable:
        spec_utils.set_inertia(body, seg.mass_kg, along(n * l0), _iso(seg.inertia_com_kg_m2))
        tip = body.add_site(name=names.tip_site, pos=along(l0), size=[0.012, 0, 0])
        tip.rgba = [1, 0.3, 0.2, 1]
        return Segment(
            body=body, hinge=hinge, distal=body, com_body=body, distal_pos=tuple(along(l0))
        )

    spec_utils.set_inertia(body, seg.body_mass_kg, [0, 0, 0], _iso(TINY_INERTIA))
    com = body.add_body(name=names.com_body, pos=along(n * l0))
    spec_utils.set_inertia(com, seg.mass_kg, [0, 0, 0], _iso(seg.inertia_com_kg_m2))
    com_slide = com.add_joint(
        name=names.com_slide,
        type=mujoco.mjtJoint.mjJNT_SLIDE,
        axis=d,
        stiffness=[seg.stiffness_n_per_m / n**2, 0.0, 0.0],
        springref=0.0,
        damping=seg.damping_n_s_per_m / n**2,
    )
    com_slide.info = f"segments: COM slide '{names.com_slide}' s = n (l - l0), spring k/n^2"
    com.add_geom(
        name=f"{names.com_body}_geom",
        type=mujoco.mjtGeom.mjGEOM_SPHERE,
        size=[1.6 * radius_m, 0, 0],
        rgba=[0.85, 0.45, 0.2, 1],
        contype=0,
        conaffinity=0,
    )
    end = body.add_body(name=names.end_body, pos=along(l0))
    spec_utils.set_inertia(end, seg.end_mass_kg, [0, 0, 0], _iso(TINY_INERTIA))
    slide = end.add_joint(name=names.slide, type=mujoco.mjtJoint.mjJNT_SLIDE, axis=d)
    slide.info = f"segments: length change '{names.slide}' dl = l - l0"
    end.add_site(name=names.tip_site, size=[0.012, 0, 0], rgba=[1, 0.3, 0.2, 1])
    # Telescoping lower part, drawn from the end back toward the COM.
    _visual_capsule(end, f"{names.body}_lower_geom", 0.0, -(1.0 - n), l0, d, 0.75 * radius_m, rgba)
    eq = spec.add_equality(
        name=names.coupling,
        type=mujoco.mjtEq.mjEQ_JOINT,
        name1=names.slide,
        name2=names.com_slide,
        data=[0.0, 1.0 / n, 0.0, 0.0, 0.0] + [0.0] * 7,
        solref=[seg.coupling_timeconst_s, seg.coupling_dampratio],
        # Impedance 0.99 (MuJoCo's default is 0.9-0.95): the coupling then sags under the
        # end's free-fall acceleration by g tc^2 (1-d) d ~ 1e-7 m instead of ~1e-6 m.
        solimp=[seg.coupling_impedance, seg.coupling_impedance, 0.001, 0.5, 2.0],
    )
    eq.info = f"segments: '{names.coupling}' keeps the COM at n*l: dl = s / n"
    return Segment(body=body, hinge=hinge, distal=end, com_body=com)


def _iso(i: float) -> list[float]:
    # Only the component about the hinge axis matters in planar motion; the others are set
    # equal so the body is a valid rigid body.
    return [i, i, i]


def _visual_capsule(
    body: mujoco.MjsBody,
    name: str,
    frac_from: float,
    frac_to: float,
    l0: float,
    d: Sequence[float],
    r: float,
    rgba: Sequence[float],
) -> None:
    """A display-only capsule along ``d`` from ``frac_from*l0`` to ``frac_to*l0`` (no mass)."""
    a = [frac_from * l0 * x + 0.0 for x in d]
    b = [frac_to * l0 * x + 0.0 for x in d]
    body.add_geom(
        name=name,
        type=mujoco.mjtGeom.mjGEOM_CAPSULE,
        fromto=[*a, *b],
        size=[r, 0, 0],
        rgba=list(rgba),
        contype=0,
        conaffinity=0,
        density=0,
    )
