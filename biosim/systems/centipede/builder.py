"""MjSpec builder of the centipede limb ([centipede] Eq. 3, Table 2, Appendix A).

Units: mm, g, s throughout, so forces are g mm/s^2 (1e-6 N), torques g mm^2/s^2 (1e-9 N m)
and gravity, when on, is 9810 mm/s^2.

Frames. The fixed body ``trunk`` carries the paper's frame (x, y, z): y is the elevation
axis and the straight leg points along +z. It is turned so that the paper's y is MuJoCo's up
(world z) and the leg points along world +x; tests compare positions in the trunk frame.

Chain ([centipede] Eq. 3; segment masses as in README)::

    trunk --phi0 (about +y, at the origin)--> coxa (m0)
          --phi1 (about -x, at the origin)--> prefemur (l1, m1)
          --phi2 (at z = l1)--> femur (l2, m2) --phi3--> tibia (l3, m3) --phi4--> tarsus (l4, m4)
          site tip at the end of l4: (0, 0, 4.5310) mm at Phi = 0.

Muscles. Each of the 45 appendix muscles is a spatial tendon between a site on its proximal
and a site on its distal segment (:mod:`muscles` places them); its spring-damper is the Table
2 stiffness of its class letter and the damping of the segment it inserts into, with the spring
length equal to the rest length. Only ``lev_tr_a`` and ``lev_tr_b`` carry actuators (muscles
pull: control = tension in [0, max_tension]); everything else moves passively.

Variant ``elements``: the five isolated muscle elements of Definition 2, one per segment:
a mass m_i on a slide, pulled back by one tendon of stiffness K* = C_i^2/(4 m_i) and damping
C_i, i.e. exactly critical (derived, README).
"""

from __future__ import annotations

import mujoco
import numpy as np

from biosim.core import spec_utils
from biosim.errors import BuildError
from biosim.systems.centipede import muscles, names
from biosim.systems.centipede.params import SEGMENT_KEYS, CentipedeParams

VARIANTS = ("limb", "elements")

#: World <- paper frame: paper x -> world y, paper y -> world z (up), paper z -> world x.
PAPER_TO_WORLD = np.array([[0.0, 0.0, 1.0], [1.0, 0.0, 0.0], [0.0, 1.0, 0.0]])
TRUNK_HEIGHT_MM = 6.0  # trunk frame above the (display-only) floor
_AXIS_PHI0 = [0.0, 1.0, 0.0]
_AXIS_INPLANE = [-1.0, 0.0, 0.0]
_TENDON_WIDTH_MM = 0.012
_SEGMENT_RGBA = [0.78, 0.55, 0.25, 1.0]
_ENVELOPE_RGBA = [0.78, 0.55, 0.25, 0.45]  # limb segments translucent: muscles show inside
_INPUT_RGBA = [0.9, 0.15, 0.15, 1.0]
_PASSIVE_RGBA = [0.35, 0.55, 0.85, 0.8]
_HIDDEN_GROUP = 3  # tendon group MuJoCo does not draw by default (draw_passive_tendons off)
_ELEMENT_REST_MM = 1.0  # element tendon rest length; the dynamics depend on elongation only


def _quat(mat: np.ndarray) -> list[float]:
    q = np.zeros(4)
    mujoco.mju_mat2Quat(q, np.ascontiguousarray(mat).ravel())
    return q.tolist()


def build(params: CentipedeParams, variant: str = "limb") -> mujoco.MjSpec:
    """Build the limb or the isolated muscle elements.

    Args:
        params: limb parameters (mm, g, s).
        variant: ``limb`` or ``elements``.

    Returns:
        An uncompiled spec; timestep and integrator are set by the runner.

    Raises:
        BuildError: unknown variant.
    """
    if variant not in VARIANTS:
        raise BuildError(f"centipede: unknown variant {variant!r}; expected one of {VARIANTS}")
    spec = spec_utils.new_spec(names.MODEL, gravity=(0.0, 0.0, -params.gravity_mm_per_s2))
    spec.visual.map.znear = 0.01
    spec.stat.extent = 8.0
    spec.stat.center = [2.5, 0.0, TRUNK_HEIGHT_MM]
    spec_utils.add_light(spec, (0.0, 0.0, 60.0))
    floor = spec_utils.add_floor(spec, size=40.0)
    floor.contype = 0
    floor.conaffinity = 0
    if variant == "elements":
        _build_elements(spec, params)
    else:
        _build_limb(spec, params)
    return spec


def _rod_inertia(mass: float, length: float, radius: float) -> list[float]:
    transverse = mass * length**2 / 12.0 + mass * radius**2 / 4.0
    return [transverse, transverse, mass * radius**2 / 2.0]


def _build_limb(spec: mujoco.MjSpec, p: CentipedeParams) -> None:
    r = p.segment_radius_mm
    trunk = spec.worldbody.add_body(
        name=names.TRUNK, pos=[0.0, 0.0, TRUNK_HEIGHT_MM], quat=_quat(PAPER_TO_WORLD)
    )
    trunk.info = "centipede.builder: fixed trunk frame = the paper's (x, y, z)"
    env = muscles.envelopes(p)
    trunk.add_geom(
        name=names.TRUNK_GEOM,
        type=mujoco.mjtGeom.mjGEOM_BOX,
        pos=env[muscles.TRUNK].pos.tolist(),
        size=env[muscles.TRUNK].size.tolist(),
        rgba=[0.45, 0.3, 0.18, 0.35],
        contype=0,
        conaffinity=0,
        density=0,
    )
    trunk.add_site(name=names.ORIGIN, size=[0.04, 0, 0], rgba=[1, 1, 0.2, 1])

    coxa = trunk.add_body(name=names.COXA)
    coxa.add_joint(
        name=names.PHI[0], type=mujoco.mjtJoint.mjJNT_HINGE, axis=_AXIS_PHI0, range=[-0.8, 0.8]
    ).info = "centipede.builder: phi0, coxa rotation about the vertical ([centipede] Eq. 3)"
    rc = 2.0 * r
    spec_utils.set_inertia(coxa, p.m0_g, [0, 0, 0], [0.4 * p.m0_g * rc**2] * 3)
    coxa.add_geom(
        name=names.COXA_GEOM,
        type=mujoco.mjtGeom.mjGEOM_SPHERE,
        size=[env[names.COXA].size[0], 0, 0],
        rgba=_ENVELOPE_RGBA,
        contype=0,
        conaffinity=0,
        density=0,
    )
    bodies = {muscles.TRUNK: trunk, names.COXA: coxa}
    origins = {muscles.TRUNK: np.zeros(3), names.COXA: np.zeros(3)}
    parent, z = coxa, 0.0
    masses = p.masses_g
    for i, (seg, length) in enumerate(zip(SEGMENT_KEYS[1:], p.links_mm, strict=True), start=1):
        body = parent.add_body(name=seg, pos=[0.0, 0.0, z - origins[parent.name][2]])
        body.info = f"centipede.builder: link l{i} ({seg}, m{i})"
        body.add_joint(
            name=names.PHI[i],
            type=mujoco.mjtJoint.mjJNT_HINGE,
            axis=_AXIS_INPLANE,
            range=[-1.6, 1.6],
        ).info = f"centipede.builder: phi{i}, in the leg plane ([centipede] Eq. 3)"
        spec_utils.set_inertia(
            body, masses[seg], [0, 0, length / 2], _rod_inertia(masses[seg], length, r)
        )
        body.add_geom(
            name=names.segment_geom(seg),
            type=mujoco.mjtGeom.mjGEOM_CAPSULE,
            fromto=[0, 0, 0, 0, 0, length],
            size=[env[seg].size[0], 0, 0],
            rgba=_ENVELOPE_RGBA,
            contype=0,
            conaffinity=0,
            density=0,
        )
        bodies[seg] = body
        origins[seg] = np.array([0.0, 0.0, z])
        parent, z = body, z + length
    parent.add_site(
        name=names.TIP, pos=[0.0, 0.0, p.links_mm[-1]], size=[0.05, 0, 0], rgba=[1, 0.2, 0.2, 1]
    )

    k = p.stiffness
    c = p.dampings
    for m in muscles.load_muscles():
        prox, dist = muscles.attachment_points(m, p)
        q_is_prox = muscles.is_origin_proximal(m, p)
        q_seg, r_seg = (m.proximal, m.distal) if q_is_prox else (m.distal, m.proximal)
        q_pt, r_pt = (prox, dist) if q_is_prox else (dist, prox)
        for site, seg, pt in (
            (names.origin_site(m.name), q_seg, q_pt),
            (names.insertion_site(m.name), r_seg, r_pt),
        ):
            bodies[seg].add_site(
                name=site, pos=(pt - origins[seg]).tolist(), size=[0.02, 0, 0], group=3
            )
        is_input = m.tendon in names.INPUTS
        t = spec.add_tendon(
            name=m.tendon,
            stiffness=[k[m.letter], 0.0, 0.0],
            damping=[c[m.distal], 0.0, 0.0],
            springlength=[m.length_from_vector, m.length_from_vector],
            width=_TENDON_WIDTH_MM * (2.0 if is_input else 1.0),
            rgba=_INPUT_RGBA if is_input else _PASSIVE_RGBA,
        )
        if not (is_input or p.draw_passive_tendons):
            t.group = _HIDDEN_GROUP
        t.info = f"centipede.builder: muscle {m.name} ({m.proximal} -> {m.distal}, K_{m.letter})"
        t.wrap_site(names.origin_site(m.name))
        t.wrap_site(names.insertion_site(m.name))

    for tendon, act in zip(names.INPUTS, names.ACTUATORS, strict=True):
        a = spec.add_actuator(
            name=act,
            target=tendon,
            trntype=mujoco.mjtTrn.mjTRN_TENDON,
            gear=[-1.0, 0, 0, 0, 0, 0],
            ctrlrange=[-p.max_tension if p.inputs_push else 0.0, p.max_tension],
            ctrllimited=True,
        )
        a.info = f"centipede.builder: tension of input muscle {tendon}"


def _build_elements(spec: mujoco.MjSpec, p: CentipedeParams) -> None:
    masses, damp = p.masses_g, p.dampings
    for i, seg in enumerate(SEGMENT_KEYS):
        y = 1.5 * (i - 2)
        spec.worldbody.add_site(
            name=names.element_anchor(seg),
            pos=[-_ELEMENT_REST_MM, y, TRUNK_HEIGHT_MM],
            size=[0.08, 0, 0],
        )
        body = spec.worldbody.add_body(name=names.element_body(seg), pos=[0.0, y, TRUNK_HEIGHT_MM])
        body.info = f"centipede.builder: muscle element of the {seg} ([centipede] Def. 2)"
        body.add_joint(
            name=names.element_slide(seg),
            type=mujoco.mjtJoint.mjJNT_SLIDE,
            axis=[1.0, 0.0, 0.0],
        )
        spec_utils.set_inertia(body, masses[seg], [0, 0, 0], [1e-3, 1e-3, 1e-3])
        body.add_geom(
            name=names.element_geom(seg),
            type=mujoco.mjtGeom.mjGEOM_SPHERE,
            size=[0.2, 0, 0],
            rgba=_SEGMENT_RGBA,
            contype=0,
            conaffinity=0,
            density=0,
        )
        body.add_site(name=names.element_insertion(seg), size=[0.05, 0, 0])
        t = spec.add_tendon(
            name=names.element_tendon(seg),
            stiffness=[p.critical_stiffness(seg), 0.0, 0.0],
            damping=[damp[seg], 0.0, 0.0],
            springlength=[_ELEMENT_REST_MM, _ELEMENT_REST_MM],
            width=0.05,
            rgba=_PASSIVE_RGBA,
        )
        t.info = f"centipede.builder: element {seg}: K* = C^2/(4m), C = C_{seg}"
        t.wrap_site(names.element_anchor(seg))
        t.wrap_site(names.element_insertion(seg))
