"""The appendix muscle tables ([centipede] Appendices A-E) and where each muscle attaches.

The tables are data files (``data/appendix_*.csv``) with the printed name next to the
corrected one ([C], README: ``dve`` -> ``dvc``, ``dvc. 1`` -> ``dvc.1``, ``pr.ta. 1`` ->
``pr.ta.l``, suffix `` E`` -> ``_E``). Appendix D's 24 gamma angles printed as
pi - arccos(u_z) are kept as printed next to the consistent value.

Frames. The appendix vectors come from the authors' CAD, in which the leg runs along +x (the
coxa-tip muscles point along x: fl.un.p.fe_E is 2.78 of its 2.79 mm along x), while Eq. 3
puts the straight leg along +z with y the elevation. The two frames share y; the appendix
frame is the Eq. 3 frame turned by -90 deg about y::

    p_leg = R p_appendix,   R = [[0, 0, -1], [0, 1, 0], [1, 0, 0]]

Attachment points. The paper gives r - q only, not q. Each muscle joins the two segments of
the connectivity of Theorem 1's mass differences (derived, README). At the rest pose
(all angles zero) we put the middle of the muscle at the centre of the joints it crosses,
moved off the first crossed joint axis by ``attachment_offset_mm`` in the direction that
makes the lever arm largest (a x u), and the two ends at mid -/+ (r - q)/2, the proximal end
on the proximal segment. So every tendon's rest vector is exactly the appendix vector.
The inputs lev.tr.a/b insert on the prefemur at a given point (``input_insertion_mm``).
This is ``params.muscle_placement = "lever"`` (default); ``"inside"`` instead translates each
vector so that its ends lie on or inside its segments' drawn envelopes (:func:`inside_points`).
"""

from __future__ import annotations

import csv
import dataclasses
import functools
import math
from pathlib import Path

import numpy as np

from biosim.systems.centipede import names
from biosim.systems.centipede.params import CentipedeParams

DATA = Path(__file__).parent / "data"

#: Appendix (CAD) frame -> Eq. 3 frame.
APPENDIX_TO_LEG = np.array([[0.0, 0.0, -1.0], [0.0, 1.0, 0.0], [1.0, 0.0, 0.0]])

TRUNK = "trunk"
_SEG_INDEX = {TRUNK: -1, "coxa": 0, "prefemur": 1, "femur": 2, "tibia": 3, "tarsus": 4}

#: (proximal, distal) segment of every muscle; connectivity from Theorem 1 (derived). The 19 passive
#: trunk-coxa muscles join trunk -> coxa; a "_E" row belongs to the muscle of the same name.
#: lev.tr.a/b: trunk -> prefemur, see README ("Input muscles"): Theorem 1 gives them m0, but a
#: muscle ending on the coxa body spans phi0 only, and two inputs on one joint would reach a
#: curve, not the Fig. 8 workspace; the levator trochanteris inserts past the coxa joint.
_CONNECTIVITY = {
    "lev.tr.a": (TRUNK, "prefemur"),
    "lev.tr.b": (TRUNK, "prefemur"),
    "lev.tr.co": ("coxa", "prefemur"),
    "dep.tr": ("coxa", "prefemur"),
    "co.fe": ("coxa", "femur"),
    "fl.un.tr": ("coxa", "femur"),
    "fl.un.p.fe": ("prefemur", "tarsus"),
    "re.ti.l": ("tibia", "tarsus"),
    "re.ti": ("tibia", "tarsus"),
    "fl.ti": ("prefemur", "tibia"),
    "dep.fe": ("prefemur", "femur"),
    "pr.fe": ("prefemur", "femur"),
    "fl.un.fe": ("femur", "tarsus"),
    "fl.ta": ("femur", "tarsus"),
    "pr.ta": ("femur", "tarsus"),
    "pr.ta.l": ("femur", "tarsus"),
}

#: Which Table 2 stiffness letter each connectivity class takes [C]; the paper's reduced
#: network (Fig. 7) names the letters but not their muscles. One letter per class.
CLASS_LETTER = {
    (TRUNK, "coxa"): "a",
    (TRUNK, "prefemur"): "a",
    ("coxa", "prefemur"): "b",
    ("coxa", "femur"): "c",
    ("prefemur", "femur"): "d",
    ("prefemur", "tibia"): "e",
    ("prefemur", "tarsus"): "f",
    ("femur", "tarsus"): "g",
    ("tibia", "tarsus"): "h",
}


@dataclasses.dataclass(frozen=True)
class Muscle:
    """One appendix row.

    Attributes:
        name: corrected name (``pr.ta.l_E``).
        name_as_printed: Appendix A's spelling.
        group: ``trunk-coxa`` or ``coxa-tip``.
        vector_mm: r - q in the appendix frame (Appendix A).
        length_mm: Appendix B.
        unit: Appendix C.
        alpha_rad, beta_rad, gamma_printed_rad: Appendix D as printed.
        gamma_corrected_rad: arccos(u_z) of Appendix C.
        gamma_status: ``ok`` or ``printed=pi-gamma``.
        proximal, distal: segments it joins.
    """

    name: str
    name_as_printed: str
    group: str
    vector_mm: np.ndarray
    length_mm: float
    unit: np.ndarray
    alpha_rad: float
    beta_rad: float
    gamma_printed_rad: float
    gamma_corrected_rad: float
    gamma_status: str
    proximal: str
    distal: str

    @property
    def letter(self) -> str:
        return CLASS_LETTER[(self.proximal, self.distal)]

    @property
    def tendon(self) -> str:
        return names.tendon_name(self.name)

    @property
    def length_from_vector(self) -> float:
        """|r - q| of Appendix A (mm); the tendon's rest length."""
        return float(np.linalg.norm(self.vector_mm))

    @property
    def vector_leg_mm(self) -> np.ndarray:
        """r - q in the Eq. 3 frame."""
        return APPENDIX_TO_LEG @ self.vector_mm


def _rows(filename: str) -> list[dict[str, str]]:
    with open(DATA / filename, newline="") as fh:
        lines = [ln for ln in fh if not ln.startswith("#")]
    return list(csv.DictReader(lines))


def _base_name(name: str) -> str:
    return name[:-2] if name.endswith("_E") else name


@functools.cache
def load_muscles() -> tuple[Muscle, ...]:
    """All 45 appendix muscles in Appendix A order."""
    lengths = {r["muscle"]: float(r["length_mm"]) for r in _rows("appendix_b_lengths.csv")}
    units = {r["muscle"]: r for r in _rows("appendix_c_unit_vectors.csv")}
    angles = {r["muscle"]: r for r in _rows("appendix_d_angles.csv")}
    out = []
    for r in _rows("appendix_a_vectors.csv"):
        name = r["muscle"]
        u, d = units[name], angles[name]
        if r["group"] == "trunk-coxa" and name not in _CONNECTIVITY:
            prox, dist = TRUNK, "coxa"
        else:
            prox, dist = _CONNECTIVITY[_base_name(name)]
        out.append(
            Muscle(
                name=name,
                name_as_printed=r["name_as_printed"],
                group=r["group"],
                vector_mm=np.array([float(r["x_mm"]), float(r["y_mm"]), float(r["z_mm"])]),
                length_mm=lengths[name],
                unit=np.array([float(u["ux"]), float(u["uy"]), float(u["uz"])]),
                alpha_rad=float(d["alpha_rad"]),
                beta_rad=float(d["beta_rad"]),
                gamma_printed_rad=float(d["gamma_rad_printed"]),
                gamma_corrected_rad=float(d["gamma_from_C_rad"]),
                gamma_status=d["gamma_status"],
                proximal=prox,
                distal=dist,
            )
        )
    return tuple(out)


def muscle(name: str) -> Muscle:
    """The muscle of a corrected name."""
    for m in load_muscles():
        if m.name == name:
            return m
    raise KeyError(name)


def load_torques() -> list[dict[str, str]]:
    """Appendix E rows as printed (group, muscle, tau_x, tau_y, tau_z)."""
    return _rows("appendix_e_torques.csv")


def joint_z_mm(params: CentipedeParams) -> np.ndarray:
    """z of the joints phi0..phi4 on the straight leg: 0, 0, l1, l1+l2, l1+l2+l3."""
    l1, l2, l3, _ = params.links_mm
    return np.array([0.0, 0.0, l1, l1 + l2, l1 + l2 + l3])


def crossed_joints(m: Muscle) -> list[int]:
    """Indices of the joints between the muscle's two segments."""
    return list(range(_SEG_INDEX[m.proximal] + 1, _SEG_INDEX[m.distal] + 1))


def attachment_points(m: Muscle, params: CentipedeParams) -> tuple[np.ndarray, np.ndarray]:
    """World points (Eq. 3 frame, rest pose) of the muscle's proximal and distal ends.

    ``params.muscle_placement`` picks the rule: ``lever`` (default, :func:`lever_points`) or
    ``inside`` (:func:`inside_points`, the ends on or inside the capped envelopes).

    Returns:
        ``(proximal_point, distal_point)``; their difference is +-(r - q) of Appendix A.
    """
    if params.muscle_placement == "inside":
        return inside_points(params)[m.name].ends
    return lever_points(m, params)


def lever_points(m: Muscle, params: CentipedeParams) -> tuple[np.ndarray, np.ndarray]:
    """The ``lever`` placement: the muscle's middle at the centre of its crossed joints, moved
    ``attachment_offset_mm`` off the first crossed joint axis along a x u (module docstring);
    lev.tr.a/b insert at ``input_insertion_mm``. ``(proximal_point, distal_point)``."""
    v = m.vector_leg_mm
    if m.name in ("lev.tr.a", "lev.tr.b"):
        lat, dors, dist = params.input_insertion_mm
        side = 1.0 if m.name == "lev.tr.a" else -1.0
        insertion = np.array([side * lat, dors, dist])
        # The trunk end is the proximal one (v points into the trunk, v_z < 0).
        return insertion - v if v[2] > 0 else insertion + v, insertion
    joints = crossed_joints(m)
    zc = float(np.mean(joint_z_mm(params)[joints]))
    axis = np.array([0.0, 1.0, 0.0]) if joints[0] == 0 else np.array([-1.0, 0.0, 0.0])
    u = v / np.linalg.norm(v)
    side = np.cross(axis, u)
    if np.linalg.norm(side) < 1e-6:  # muscle along the axis: no lever arm in any case
        side = np.cross(np.array([0.0, 0.0, 1.0]), u)
    side /= np.linalg.norm(side)
    mid = np.array([0.0, 0.0, zc]) + params.attachment_offset_mm * side
    a, b = mid - v / 2, mid + v / 2
    return (a, b) if a[2] <= b[2] else (b, a)


def is_origin_proximal(m: Muscle, params: CentipedeParams) -> bool:
    """True when q (the start point) is the proximal end, i.e. r - q points distally."""
    prox, dist = attachment_points(m, params)
    return bool(np.allclose(dist - prox, m.vector_leg_mm))


def gamma_from_unit(m: Muscle) -> float:
    """arccos(u_z) of Appendix C (the consistent Appendix D gamma)."""
    return math.acos(max(-1.0, min(1.0, float(m.unit[2]))))


# --- Drawn segment envelopes and the placement residual (display only) ----------------------
#
# The muscle ends above are placed for the mechanics (rest vector = Appendix A, lever arm =
# attachment_offset_mm; or by the ``inside`` placement below); the drawn segments are then
# sized around them [C]: each envelope is
# just large enough to hold its segment's muscle ends, capped at a plausible anatomical size
# (README "Muscles -> tendons"). Visual geoms only (contype = conaffinity = 0, density 0 on
# bodies with explicit inertia), so the physics does not depend on them (tested).

#: Trunk box (paper frame, mm) [C]: lateral half-width 2.0 mm (4 mm wide trunk), reaching
#: 3.0 mm into the body; its distal face is the body wall at the coxa joint (z = 0) at the
#: most, and its dorso-ventral half-height is capped at 0.75 mm (a 1.5 mm thick trunk).
TRUNK_HALF_WIDTH_MM = 2.0
TRUNK_INNER_Z_MM = -3.0
TRUNK_WALL_Z_MM = 0.0
TRUNK_MAX_HALF_HEIGHT_MM = 0.75
#: Smallest drawn sizes (mm): the previous drawing (trunk 0.5 mm half-height, distal face at
#: z = -0.2; coxa 0.12 mm, links 0.06 (1 - 0.1 i) mm) where no muscle end needs more.
_TRUNK_MIN_HALF_HEIGHT_MM = 0.5
_TRUNK_MIN_WALL_Z_MM = -0.2
_MIN_RADIUS_MM = 0.05


@dataclasses.dataclass(frozen=True)
class Envelope:
    """The drawn shape of one segment, in that segment's body frame (mm).

    Attributes:
        segment: ``trunk``, ``coxa``, ``prefemur`` .. ``tarsus``.
        kind: ``box`` (trunk), ``sphere`` (coxa, at the joint), ``capsule`` (a link, along its
            axis from 0 to ``length``).
        pos: box centre (zero for the others).
        size: box half-sizes; sphere/capsule radius in ``size[0]``.
        length: capsule axis length (the link length), 0 otherwise.
        needed: the size that would contain every muscle end (same layout as ``size``).
    """

    segment: str
    kind: str
    pos: np.ndarray
    size: np.ndarray
    length: float
    needed: np.ndarray


def segment_ends(params: CentipedeParams) -> dict[str, list[tuple[str, np.ndarray]]]:
    """Muscle ends per segment, ``(site name, position in the segment's body frame)``.

    The body frames are the Eq. 3 frame shifted to the start of each link (trunk and coxa: the
    origin), exactly as the builder places the sites.
    """
    z0 = dict(zip(names.SEGMENTS[1:], joint_z_mm(params)[1:], strict=True))
    z0.update({TRUNK: 0.0, "coxa": 0.0})
    out: dict[str, list[tuple[str, np.ndarray]]] = {s: [] for s in (TRUNK, *names.SEGMENTS)}
    for m in load_muscles():
        prox, dist = attachment_points(m, params)
        q_prox = is_origin_proximal(m, params)
        ends = (
            (
                names.origin_site(m.name),
                m.proximal if q_prox else m.distal,
                prox if q_prox else dist,
            ),
            (
                names.insertion_site(m.name),
                m.distal if q_prox else m.proximal,
                dist if q_prox else prox,
            ),
        )
        for site, seg, pt in ends:
            out[seg].append((site, pt - np.array([0.0, 0.0, z0[seg]])))
    return out


def _axis_distance(p: np.ndarray, length: float) -> np.ndarray:
    """Distance of points p (n, 3) from the segment 0..length of the local z axis."""
    z = np.clip(p[:, 2], 0.0, length)
    return np.linalg.norm(p - np.c_[np.zeros((len(p), 2)), z], axis=1)


def envelopes(params: CentipedeParams) -> dict[str, Envelope]:
    """The drawn envelope of every segment (see the module comment above; [C])."""
    ends = {s: np.array([p for _, p in e]) for s, e in segment_ends(params).items()}
    cap = params.envelope_max_radius_mm
    t = ends[TRUNK]
    h_need = float(np.abs(t[:, 1]).max())
    z_need = float(t[:, 2].max())
    half_h = min(max(h_need, _TRUNK_MIN_HALF_HEIGHT_MM), TRUNK_MAX_HALF_HEIGHT_MM)
    wall = min(max(z_need, _TRUNK_MIN_WALL_Z_MM), TRUNK_WALL_Z_MM)
    half_w = max(TRUNK_HALF_WIDTH_MM, float(np.abs(t[:, 0]).max()))
    env = {
        TRUNK: Envelope(
            TRUNK,
            "box",
            np.array([0.0, 0.0, 0.5 * (TRUNK_INNER_Z_MM + wall)]),
            np.array([half_w, half_h, 0.5 * (wall - TRUNK_INNER_Z_MM)]),
            0.0,
            np.array([float(np.abs(t[:, 0]).max()), h_need, z_need]),
        )
    }
    r_coxa = float(np.linalg.norm(ends["coxa"], axis=1).max())
    env["coxa"] = Envelope(
        "coxa",
        "sphere",
        np.zeros(3),
        np.array([min(max(r_coxa, _MIN_RADIUS_MM), cap), 0.0, 0.0]),
        0.0,
        np.array([r_coxa, 0.0, 0.0]),
    )
    for seg, length in zip(names.SEGMENTS[1:], params.links_mm, strict=True):
        r = float(_axis_distance(ends[seg], length).max()) if len(ends[seg]) else 0.0
        env[seg] = Envelope(
            seg,
            "capsule",
            np.zeros(3),
            np.array([min(max(r, _MIN_RADIUS_MM), cap), 0.0, 0.0]),
            float(length),
            np.array([r, 0.0, 0.0]),
        )
    return env


def outside_distance(env: Envelope, p: np.ndarray) -> np.ndarray:
    """Distance (mm) of points p (n, 3, body frame) outside the envelope; 0 on or inside."""
    p = np.atleast_2d(p)
    if env.kind == "box":
        return np.linalg.norm(np.maximum(np.abs(p - env.pos) - env.size, 0.0), axis=1)
    if env.kind == "sphere":
        return np.maximum(np.linalg.norm(p - env.pos, axis=1) - env.size[0], 0.0)
    return np.maximum(_axis_distance(p, env.length) - env.size[0], 0.0)


def placement_residual(params: CentipedeParams) -> dict[str, float]:
    """Site name -> distance (mm) of that muscle end outside its segment's drawn envelope."""
    env = envelopes(params)
    return {
        site: float(outside_distance(env[seg], p)[0])
        for seg, items in segment_ends(params).items()
        for site, p in items
    }


# --- The ``inside`` placement (params.muscle_placement = "inside") ---------------------------
#
# The paper gives r - q only, so where a muscle sits is a choice [C]. ``inside`` translates
# each muscle's rest vector v (direction and length kept exactly) so that both ends lie on or
# inside the capped envelopes of its two segments (trunk box 4 x 1.5 x 3 mm, coxa sphere and
# link capsules of radius envelope_max_radius_mm). Each envelope is convex, so for a muscle
# with proximal end c the set of c with both ends inside is convex (c in E_p and c + w in
# E_d); it is solved per muscle with scipy's SLSQP from fixed starts (deterministic):
#
# 1. If that set is not empty, the chosen c maximises the lever arm about the first crossed
#    joint, keeping the sign of the ``lever`` placement's (a linear objective on a convex
#    set): over-damping (Def. 2) grows with the lever arm, and the same sign keeps each
#    spring's torque direction, so this is the inside placement closest in mechanics to the
#    validated one (README "Muscle placement"); where no inside placement has that sign
#    (co.fe_E), the largest lever arm of the other. The inputs lev.tr.a/b instead take the inside
#    placement nearest their stated insertion (input_insertion_mm), which lies outside the
#    prefemur capsule (0.67 mm from its axis).
# 2. If it is empty (the muscle is longer than its two envelopes allow), c minimises the
#    larger of the two ends' distances outside their envelopes (the placement residual of
#    that muscle), then maximises the lever arm among the c within 1e-9 mm of that optimum.
#
# The drawn envelopes are then sized from these ends by the same rule as for ``lever``
# (:func:`envelopes`: just large enough, at most the caps), so the residual against the drawn
# geoms equals the one solved here.

#: Ends are placed this far inside their envelope (mm), so the solver's rounding leaves them
#: on or inside it (outside_distance exactly 0).
INSIDE_MARGIN_MM = 1e-7
#: Among the minimax placements of a muscle that does not fit, the lever arm is maximised
#: within this much (mm) of the optimal residual.
MINIMAX_SLACK_MM = 1e-9
#: The minimax step stops this deep inside (mm): enough to show that a muscle fits.
_FITS_DEPTH_MM = -1e-5


@dataclasses.dataclass(frozen=True)
class Placement:
    """One muscle under the ``inside`` placement.

    Attributes:
        ends: ``(proximal_point, distal_point)`` (Eq. 3 frame, rest pose, mm).
        residual_mm: the larger of the two ends' distances outside their capped envelopes.
        lever_arm_mm: u . (n x (b - o)) about the first crossed joint (u from proximal to
            distal end b).
        fits: both ends on or inside (``residual_mm`` = 0).
    """

    ends: tuple[np.ndarray, np.ndarray]
    residual_mm: float
    lever_arm_mm: float
    fits: bool


def segment_origin_z(params: CentipedeParams) -> dict[str, float]:
    """z (Eq. 3 frame, mm) of each segment's body origin on the straight leg."""
    z0 = dict(zip(names.SEGMENTS[1:], joint_z_mm(params)[1:], strict=True))
    z0.update({TRUNK: 0.0, "coxa": 0.0})
    return {k: float(v) for k, v in z0.items()}


def capped_envelopes(params: CentipedeParams) -> dict[str, Envelope]:
    """The largest drawn envelopes (body frames): trunk box at its caps (half-sizes 2.0,
    0.75, 1.5 mm, distal face at the body wall z = 0), coxa sphere and link capsules of
    radius ``envelope_max_radius_mm``. What the ``inside`` placement fits the ends into."""
    cap = params.envelope_max_radius_mm
    half_z = 0.5 * (TRUNK_WALL_Z_MM - TRUNK_INNER_Z_MM)
    box = np.array([TRUNK_HALF_WIDTH_MM, TRUNK_MAX_HALF_HEIGHT_MM, half_z])
    env = {
        TRUNK: Envelope(
            TRUNK, "box", np.array([0.0, 0.0, TRUNK_INNER_Z_MM + half_z]), box, 0.0, box
        ),
        "coxa": Envelope(
            "coxa", "sphere", np.zeros(3), np.array([cap, 0.0, 0.0]), 0.0, np.array([cap, 0.0, 0.0])
        ),
    }
    for seg, length in zip(names.SEGMENTS[1:], params.links_mm, strict=True):
        env[seg] = Envelope(
            seg,
            "capsule",
            np.zeros(3),
            np.array([cap, 0.0, 0.0]),
            float(length),
            np.array([cap, 0.0, 0.0]),
        )
    return env


def signed_distance(env: Envelope, p: np.ndarray) -> float:
    """Signed distance (mm) of one point (body frame) from the envelope's surface: > 0
    outside (then equal to :func:`outside_distance`), < 0 inside."""
    if env.kind == "box":
        q = np.abs(p - env.pos) - env.size
        return float(np.linalg.norm(np.maximum(q, 0.0)) + min(q.max(), 0.0))
    if env.kind == "sphere":
        return float(np.linalg.norm(p - env.pos) - env.size[0])
    return float(_axis_distance(np.atleast_2d(p), env.length)[0] - env.size[0])


def _inside_constraints(env: Envelope, shift: np.ndarray, margin: float) -> list[dict]:
    """SLSQP inequality constraints (>= 0) holding the point x + shift inside ``env``
    shrunk by ``margin`` (x: the proximal end, Eq. 3 frame; shift includes the body origin).
    Box: six linear faces; sphere/capsule: R^2 - d^2 (continuously differentiable)."""
    if env.kind == "box":
        lo = env.pos - env.size + margin
        hi = env.pos + env.size - margin
        return [
            {"type": "ineq", "fun": lambda x: np.r_[x[:3] + shift - lo, hi - x[:3] - shift]},
        ]
    r2 = (env.size[0] - margin) ** 2
    if env.kind == "sphere":
        return [{"type": "ineq", "fun": lambda x: r2 - float(np.sum((x[:3] + shift) ** 2))}]

    def capsule(x: np.ndarray) -> float:
        p = x[:3] + shift
        return r2 - float(np.sum((p - np.array([0.0, 0.0, np.clip(p[2], 0.0, env.length)])) ** 2))

    return [{"type": "ineq", "fun": capsule}]


def _first_axis(m: Muscle, params: CentipedeParams) -> tuple[np.ndarray, np.ndarray]:
    """Axis n and a point o of the first joint the muscle crosses (Eq. 3 frame)."""
    j = crossed_joints(m)[0]
    n = np.array([0.0, 1.0, 0.0]) if j == 0 else np.array([-1.0, 0.0, 0.0])
    return n, np.array([0.0, 0.0, float(joint_z_mm(params)[j])])


def _solve_inside(m: Muscle, params: CentipedeParams) -> Placement:
    from scipy.optimize import minimize  # scipy is a dependency; imported only when used

    cap_env = capped_envelopes(params)
    z0 = segment_origin_z(params)
    env_p, env_d = cap_env[m.proximal], cap_env[m.distal]
    sh_p = -np.array([0.0, 0.0, z0[m.proximal]])
    lever_prox, lever_dist = lever_points(m, params)
    w = lever_dist - lever_prox  # proximal -> distal: +-(r - q), kept exactly
    sh_d = w - np.array([0.0, 0.0, z0[m.distal]])
    u = w / np.linalg.norm(w)
    n, o = _first_axis(m, params)

    def lever(x: np.ndarray) -> float:
        return float(u @ np.cross(n, x[:3] + w - o))

    sign = 1.0 if lever(lever_prox) >= 0.0 else -1.0
    is_input = m.name in ("lev.tr.a", "lev.tr.b")
    insertion = lever_dist  # the stated insertion of the inputs (their distal end)

    def centre(env: Envelope, z: float) -> np.ndarray:
        return env.pos + np.array([0.0, 0.0, z + 0.5 * env.length])

    mid = 0.5 * (centre(env_p, z0[m.proximal]) + centre(env_d, z0[m.distal]))
    starts = [
        lever_prox,
        mid - 0.5 * w,
        centre(env_p, z0[m.proximal]),
        centre(env_d, z0[m.distal]) - w,
    ]

    def residual(x: np.ndarray) -> float:
        return max(
            float(outside_distance(env_p, x[:3] + sh_p)[0]),
            float(outside_distance(env_d, x[:3] + sh_d)[0]),
        )

    # Step 0: the least signed distance reachable (< 0: the muscle fits with room to spare).
    c_minimax, t_signed = _minimax(env_p, sh_p, env_d, sh_d, starts)
    if is_input and residual(lever_prox) == 0.0:  # the stated insertion fits: kept
        return Placement((lever_prox, lever_dist), 0.0, lever(lever_prox), True)
    cons = _inside_constraints(env_p, sh_p, INSIDE_MARGIN_MM) + _inside_constraints(
        env_d, sh_d, INSIDE_MARGIN_MM
    )

    def fit(obj) -> np.ndarray | None:
        best, best_f = None, math.inf
        for x0 in (c_minimax, *starts) if t_signed <= INSIDE_MARGIN_MM else ():
            r = minimize(
                obj, x0, method="SLSQP", constraints=cons, options={"ftol": 1e-14, "maxiter": 500}
            )
            if residual(r.x) == 0.0 and r.fun < best_f - 1e-12:
                best, best_f = r.x[:3].copy(), float(r.fun)
        return best

    if is_input:
        best = fit(lambda x: float(np.sum((x[:3] + w - insertion) ** 2)))
    else:
        best = fit(lambda x: -sign * lever(x))
        if best is not None and sign * lever(best) < 0.0:
            # No inside placement has the lever sign: the largest lever arm of the other.
            best = fit(lambda x: sign * lever(x))
    if best is None:  # does not fit: the least residual, then the largest lever arm
        best = _best_near_minimax(
            env_p, sh_p, env_d, sh_d, c_minimax, lambda x: -sign * lever(x), residual
        )
    res = residual(best)
    return Placement((best.copy(), best + w), res, lever(best), res == 0.0)


def _minimax(env_p, sh_p, env_d, sh_d, starts) -> tuple[np.ndarray, float]:
    """c minimising the larger signed distance of the two ends (epigraph form, SLSQP from
    each start; the best kept). Returns ``(c, t)``; the placement residual is max(t, 0)."""
    from scipy.optimize import minimize

    def larger(x: np.ndarray) -> float:
        return max(signed_distance(env_p, x[:3] + sh_p), signed_distance(env_d, x[:3] + sh_d))

    cons = [
        {"type": "ineq", "fun": lambda x: x[3] - signed_distance(env_p, x[:3] + sh_p)},
        {"type": "ineq", "fun": lambda x: x[3] - signed_distance(env_d, x[:3] + sh_d)},
    ]
    best, best_t = None, math.inf
    for x0 in starts:
        r = minimize(
            lambda x: x[3],
            np.r_[x0, larger(x0)],
            method="SLSQP",
            constraints=cons,
            bounds=[(None, None)] * 3 + [(_FITS_DEPTH_MM, None)],
            options={"ftol": 1e-15, "maxiter": 1000},
        )
        t = larger(r.x)
        if t < best_t - 1e-12:
            best, best_t = r.x[:3].copy(), t
        if best_t <= 0.5 * _FITS_DEPTH_MM:  # fits with room: no need to go deeper
            break
    return best, best_t


def _best_near_minimax(env_p, sh_p, env_d, sh_d, c0, obj, residual) -> np.ndarray:
    """A muscle that cannot fit: the best ``obj`` within MINIMAX_SLACK_MM of the minimax
    residual at c0 (c0 itself if the solver finds nothing better)."""
    from scipy.optimize import minimize

    bound = residual(c0) + MINIMAX_SLACK_MM
    cons = [
        {"type": "ineq", "fun": lambda x: bound - outside_distance(env_p, x[:3] + sh_p)[0]},
        {"type": "ineq", "fun": lambda x: bound - outside_distance(env_d, x[:3] + sh_d)[0]},
    ]
    r = minimize(
        obj, c0, method="SLSQP", constraints=cons, options={"ftol": 1e-15, "maxiter": 1000}
    )
    if residual(r.x) <= bound and r.fun <= obj(c0):
        return r.x[:3].copy()
    return c0


@functools.lru_cache(maxsize=8)
def inside_points(params: CentipedeParams) -> dict[str, Placement]:
    """The ``inside`` placement of every muscle (see the comment above), by muscle name."""
    return {m.name: _solve_inside(m, params) for m in load_muscles()}
