"""Parameters of the 34-DOF human model (SI: m, kg, s, N, rad in the model).

Sources, per value (keys in docs/papers.md; reasoning in the README "Provenance"):

* joint placement and axes: [human34] Table 1 (modified DH, ``data/dh_table1.csv``),
  evaluated at all theta = 0 by :func:`dh_zero_pose`; the symbols the paper leaves without
  numbers (hip and shoulder offsets, d6, L7 of the leg, beta, gamma) are choices (C);
* segment masses, lengths, COM distances and principal inertias: [human34] Table 2
  (``data/table2_anthropometry.csv``), the Thorax_Abdomen and Pelvis rows (never the
  combined Torso row); they equal [deleva1996] female fractions x 63 kg (tested);
* the foot row split 85 % hindfoot / 15 % toes (C);
* AFO springs, actuator limits, friction, the upper-body servo limits: choices (C).
"""

from __future__ import annotations

import csv
import dataclasses
import functools
import io
import math
from importlib import resources
from typing import ClassVar

import numpy as np

from biosim.core.randomize import PerturbationScale
from biosim.core.schema import Bool, bounded, params_dataclass
from biosim.systems.human import names

#: Table 2 rows the 17 model segments use (the combined Torso row is never used).
TABLE2_ROWS = ("Skull", "Thorax_Abdomen", "Pelvis", "Thigh", "Shank", "Foot", "Upper_Arm",
               "Forearm", "Hand")  # fmt: skip
#: [deleva1996] female rows whose mass fraction x 63 kg gives each Table 2 row (derived).
DELEVA_ROWS = {
    "Skull": ("head",),
    "Thorax_Abdomen": ("upper_trunk", "middle_trunk"),
    "Pelvis": ("lower_trunk",),
    "Torso": ("trunk",),
    "Thigh": ("thigh",),
    "Shank": ("shank",),
    "Foot": ("foot",),
    "Upper_Arm": ("upper_arm",),
    "Forearm": ("forearm",),
    "Hand": ("hand",),
}

#: OpenSim sign of each joint relative to the DH joint axis z_i of Table 1 (+1: the model's
#: axis is z_i, -1: it is -z_i), so that every coordinate has OpenSim's positive direction:
#: flexion, adduction, internal rotation, knee flexion, ankle dorsiflexion, subtalar
#: inversion, MTP extension (toes up), elbow flexion, pronation, wrist flexion, ulnar
#: deviation (README "Joints and signs"; checked against the anatomical axes in the tests).
DH_SIGN = {
    "r": {"hip_flexion": 1, "hip_adduction": 1, "hip_rotation": -1, "knee_angle": -1,
          "ankle_angle": 1, "subtalar_angle": 1, "mtp_angle": 1, "arm_flex": 1, "arm_add": 1,
          "arm_rot": -1, "elbow_flex": 1, "pro_sup": -1, "wrist_flex": 1, "wrist_dev": 1},
    "l": {"hip_flexion": -1, "hip_adduction": -1, "hip_rotation": 1, "knee_angle": 1,
          "ankle_angle": -1, "subtalar_angle": -1, "mtp_angle": -1, "arm_flex": -1,
          "arm_add": -1, "arm_rot": 1, "elbow_flex": -1, "pro_sup": 1, "wrist_flex": -1,
          "wrist_dev": -1},
}  # fmt: skip

#: Axes of the lumbar and neck joints (the paper gives no DH rows for them; 3 hinges each in
#: the order flexion/extension, lateral bending, axial rotation, choice): OpenSim signs,
#: lumbar extension +, neck flexion +, bending to the right +, rotation to the left +.
TRUNK_AXES = {
    "lumbar_extension": (0.0, -1.0, 0.0),
    "lumbar_bending": (1.0, 0.0, 0.0),
    "lumbar_rotation": (0.0, 0.0, 1.0),
    "neck_flexion": (0.0, 1.0, 0.0),
    "neck_bending": (1.0, 0.0, 0.0),
    "neck_rotation": (0.0, 0.0, 1.0),
}

#: Joint ranges (deg), OpenSim signs (choice: the ranges of OpenSim's full-body gait model
#: rounded, trunk and neck from physiological ranges of motion).
JOINT_RANGE_DEG = {
    "hip_flexion": (-30.0, 120.0), "hip_adduction": (-50.0, 30.0),
    "hip_rotation": (-40.0, 40.0), "knee_angle": (0.0, 120.0),
    "ankle_angle": (-40.0, 30.0), "subtalar_angle": (-20.0, 20.0),
    "mtp_angle": (-30.0, 60.0),
    "lumbar_extension": (-60.0, 30.0), "lumbar_bending": (-30.0, 30.0),
    "lumbar_rotation": (-30.0, 30.0),
    "neck_flexion": (-50.0, 60.0), "neck_bending": (-40.0, 40.0),
    "neck_rotation": (-70.0, 70.0),
    "arm_flex": (-60.0, 150.0), "arm_add": (-120.0, 30.0), "arm_rot": (-90.0, 90.0),
    "elbow_flex": (0.0, 150.0), "pro_sup": (-90.0, 90.0), "wrist_flex": (-70.0, 70.0),
    "wrist_dev": (-25.0, 35.0),
}  # fmt: skip


@dataclasses.dataclass(frozen=True)
class Table2Row:
    """One row of Table 2 (SI)."""

    segment: str
    mass_kg: float
    length_m: float
    com_m: float
    r_s_m: float
    r_t_m: float
    r_l_m: float
    ixx: float  # sagittal
    iyy: float  # transverse
    izz: float  # longitudinal


def _data_text(name: str) -> str:
    return resources.files("biosim.systems.human").joinpath("data", name).read_text()


def _rows(name: str) -> list[dict[str, str]]:
    lines = [ln for ln in _data_text(name).splitlines() if ln and not ln.startswith("#")]
    return list(csv.DictReader(io.StringIO("\n".join(lines))))


@functools.cache
def table2() -> dict[str, Table2Row]:
    """[human34] Table 2, every row (the combined Torso row included, for the audit)."""
    out = {}
    for r in _rows("table2_anthropometry.csv"):
        v = [float(r[k]) for k in list(r)[1:]]
        out[r["segment"]] = Table2Row(r["segment"], *v)
    return out


@functools.cache
def dh_table() -> tuple[dict[str, str], ...]:
    """[human34] Table 1 as printed (``data/dh_table1.csv``), one dict per row."""
    return tuple(_rows("dh_table1.csv"))


@params_dataclass
class HumanParams:
    """The human model with the orthosis.

    Attributes:
        hip_offset_x_m, hip_offset_y_m, hip_offset_z_m: hip joint centre from the pelvis COM
            (P_x, |P_y|, P_z of Table 1's legs; choice: z = -(0.18 - 0.0886), the pelvis COM
            measured from the top; y = 0.085).
        lumbar_above_pelvis_com_m: lumbar joint above the pelvis COM (choice: 0.0886).
        shoulder_offset_x_m, shoulder_offset_y_m, shoulder_offset_z_m: shoulder centre from
            the thorax-abdomen COM (P_*A of Table 1's arms; choice: 0.17 m is half a 1.70 m
            adult's shoulder width, 0.09 m puts the shoulders near the top of the segment).
        skull_com_above_neck_m: head COM above the neck joint (choice: Table 2's 0.1847 is
            implausible, README "The paper's errors").
        d6_m: ankle -> MTP along the subtalar/foot axis (Table 1's d6, choice).
        toe_length_m: MTP -> toe tip (Table 1's leg L7, choice).
        gamma_deg: foot inclination (Table 1's gamma, choice).
        beta_deg: frontal knee angle (Table 1's beta, choice 0: straight legs).
        mtp_height_m: MTP joint centre above the sole (choice: 0.025 m of forefoot and
            sole below the joint; with d6 and gamma it puts the ankle 0.076 m high).
        foot_width_m: width of the sole boxes (choice: 0.09 m, a shod adult forefoot).
        toe_mass_fraction: share of Table 2's foot row on the toes body (choice 0.15).
        friction: foot-floor sliding friction coefficient (choice: 1.0, a rubber sole on a
            dry floor; high enough that no scenario here is limited by slip).
        afo_ankle_n_m_per_rad, afo_subtalar_n_m_per_rad, afo_mtp_n_m_per_rad: AFO spring
            stiffness, rest at 0 (choice, README "Orthosis").
        afo_damping_n_m_s_per_rad: AFO damping at the three joints (choice: 1, the same as
            the other hinges' tissue damping: the AFO is spring-loaded, not damped).
        joint_damping_n_m_s_per_rad: passive damping of every other hinge (tissue, choice).
        hip_torque_limit_n_m, knee_torque_limit_n_m: orthosis motor limits (choice: 150 and
            120 N m, about 2.4 and 1.9 N m/kg for 63 kg, above the moments standing, the push
            and the squat need; the walks reach them, README "Assisted walking").
        lumbar_torque_limit_n_m, neck_torque_limit_n_m, shoulder_torque_limit_n_m,
        elbow_torque_limit_n_m, forearm_torque_limit_n_m, wrist_torque_limit_n_m:
            upper-body servo limits (the user's voluntary upper body; choice).
        floor_contact: feet and body collide with the floor (off for the walking inverse
            dynamics, where the pelvis residual carries the ground reaction).
        gravity_m_per_s2: g.
        walk_aids: add the assisted-walking devices on the pelvis free joint (README
            "Assisted walking"): the body-weight-support harness (one vertical force motor,
            ``harness_bws``) and the pelvis stabiliser (a lateral force motor and roll,
            pitch and yaw torque motors, ``stabiliser_*``); off: the model is unchanged.
        harness_force_limit_n: force limit of the harness motor (choice: 400 N, about 65 %
            of body weight).
        stabiliser_force_limit_n: lateral stabiliser force limit (choice: 150 N, a quarter
            of body weight, what arms on a walker frame can push sideways).
        stabiliser_torque_limit_n_m: roll/pitch/yaw stabiliser torque limit (choice: 80 N m,
            about that force on the half-metre lever of a walker's hand grips).
    """

    hip_offset_x_m: bounded(-0.2, 0.2) = 0.0
    hip_offset_y_m: bounded(0.02, 0.3) = 0.085
    hip_offset_z_m: bounded(-0.3, 0.0) = -0.0914
    lumbar_above_pelvis_com_m: bounded(0.0, 0.3) = 0.0886
    shoulder_offset_x_m: bounded(-0.2, 0.2) = 0.0
    shoulder_offset_y_m: bounded(0.05, 0.4) = 0.17
    shoulder_offset_z_m: bounded(-0.2, 0.3) = 0.09
    skull_com_above_neck_m: bounded(0.0, 0.3) = 0.10
    d6_m: bounded(0.05, 0.3) = 0.15
    toe_length_m: bounded(0.01, 0.15) = 0.05
    gamma_deg: bounded(0.0, 45.0) = 20.0
    beta_deg: bounded(-15.0, 15.0) = 0.0
    mtp_height_m: bounded(0.005, 0.06) = 0.025
    foot_width_m: bounded(0.03, 0.2) = 0.09
    toe_mass_fraction: bounded(0.01, 0.5) = 0.15
    friction: bounded(0.05, 3.0) = 1.0
    afo_ankle_n_m_per_rad: bounded(0.0, 1e4) = 115.0
    afo_subtalar_n_m_per_rad: bounded(0.0, 1e4) = 57.0
    afo_mtp_n_m_per_rad: bounded(0.0, 1e4) = 17.0
    afo_damping_n_m_s_per_rad: bounded(0.0, 1e3) = 1.0
    joint_damping_n_m_s_per_rad: bounded(0.0, 1e3) = 1.0
    hip_torque_limit_n_m: bounded(1.0, 1e4) = 150.0
    knee_torque_limit_n_m: bounded(1.0, 1e4) = 120.0
    lumbar_torque_limit_n_m: bounded(1.0, 1e4) = 150.0
    neck_torque_limit_n_m: bounded(1.0, 1e3) = 20.0
    shoulder_torque_limit_n_m: bounded(1.0, 1e3) = 40.0
    elbow_torque_limit_n_m: bounded(1.0, 1e3) = 30.0
    forearm_torque_limit_n_m: bounded(0.1, 1e3) = 5.0
    wrist_torque_limit_n_m: bounded(0.1, 1e3) = 8.0
    floor_contact: Bool = True
    gravity_m_per_s2: bounded(1e-3, 1e3) = 9.81
    walk_aids: Bool = False
    harness_force_limit_n: bounded(1.0, 1e4) = 400.0
    stabiliser_force_limit_n: bounded(1.0, 1e4) = 150.0
    stabiliser_torque_limit_n_m: bounded(1.0, 1e4) = 80.0

    def torque_limit(self, joint: str) -> float:
        """Actuator limit (N m) of the servo or motor on ``joint``."""
        base = joint[:-2] if joint[-2:] in ("_r", "_l") else joint
        if base in ("hip_flexion", "hip_adduction", "hip_rotation"):
            return self.hip_torque_limit_n_m
        if base == "knee_angle":
            return self.knee_torque_limit_n_m
        if base.startswith("lumbar"):
            return self.lumbar_torque_limit_n_m
        if base.startswith("neck"):
            return self.neck_torque_limit_n_m
        if base.startswith("arm_"):
            return self.shoulder_torque_limit_n_m
        if base == "elbow_flex":
            return self.elbow_torque_limit_n_m
        if base == "pro_sup":
            return self.forearm_torque_limit_n_m
        return self.wrist_torque_limit_n_m

    @property
    def ankle_height_m(self) -> float:
        """Ankle centre above the sole at the zero pose (derived: d6 sin(gamma) + MTP height)."""
        return self.d6_m * math.sin(math.radians(self.gamma_deg)) + self.mtp_height_m

    @property
    def heel_length_m(self) -> float:
        """Heel end behind the ankle (derived: Table 2 foot length minus d6 cos(gamma) + L7)."""
        foot = table2()["Foot"].length_m
        return foot - self.d6_m * math.cos(math.radians(self.gamma_deg)) - self.toe_length_m

    @property
    def standing_pelvis_height_m(self) -> float:
        """Pelvis COM above the floor at the zero pose, soles on the floor (derived)."""
        t = table2()
        leg = t["Thigh"].length_m + t["Shank"].length_m
        return (
            -self.hip_offset_z_m
            + leg * math.cos(math.radians(self.beta_deg))
            + (self.ankle_height_m)
        )


# --- Table 1 at the zero pose ------------------------------------------------------------
def _rx(a: float) -> np.ndarray:
    c, s = math.cos(a), math.sin(a)
    t = np.eye(4)
    t[1:3, 1:3] = [[c, -s], [s, c]]
    return t


def _rz(a: float) -> np.ndarray:
    c, s = math.cos(a), math.sin(a)
    t = np.eye(4)
    t[0:2, 0:2] = [[c, -s], [s, c]]
    return t


def _tr(x: float, z: float) -> np.ndarray:
    t = np.eye(4)
    t[0, 3], t[2, 3] = x, z
    return t


def dh_symbols(p: HumanParams, limb: str, theta_deg: tuple[float, ...] = (0.0,) * 7) -> dict:
    """Numbers for Table 1's symbols of ``limb`` (``left_leg`` ...): lengths from Table 2,
    the rest from ``p`` (choices); P_y is a distance along the DH z_1 axis, so both sides
    take the positive offset."""
    t = table2()
    leg = limb.endswith("leg")
    s = {f"theta{k + 1}": theta_deg[k] for k in range(7)}
    s |= {"beta": p.beta_deg, "gamma": p.gamma_deg}
    if leg:
        s |= {"d3": t["Thigh"].length_m, "l4": t["Shank"].length_m, "d6": p.d6_m,
              "L7": p.toe_length_m}  # fmt: skip
        for side in ("LL", "RL"):
            s |= {f"P_x{side}": p.hip_offset_x_m, f"P_y{side}": p.hip_offset_y_m,
                  f"P_z{side}": p.hip_offset_z_m}  # fmt: skip
    else:
        s |= {"d3": t["Upper_Arm"].length_m, "d5": t["Forearm"].length_m,
              "L7": t["Hand"].length_m}  # fmt: skip
        for side in ("LA", "RA"):
            s |= {f"P_x{side}": p.shoulder_offset_x_m, f"P_y{side}": p.shoulder_offset_y_m,
                  f"P_z{side}": p.shoulder_offset_z_m}  # fmt: skip
    return s


def _eval(expr: str, sym: dict) -> float:
    # Table 1's cells are sums of symbols and numbers ("theta2-90-beta", "90+beta").
    total, sign, tok = 0.0, 1.0, ""
    for ch in expr.replace(" ", "") + "+":
        if ch in "+-" and tok:
            total += sign * (float(tok) if tok[0].isdigit() else float(sym[tok]))
            tok = ""
        if ch in "+-":
            sign = 1.0 if ch == "+" else -1.0
        else:
            tok += ch
    return total


def dh_frames(p: HumanParams, limb: str, theta_deg: tuple[float, ...] = (0.0,) * 7) -> list:
    """Frames of Table 1's chain ``limb`` relative to its base (Pv or T), ``[(row, 4x4)]``.

    Each row is ``Rx(alpha) Tx(a) Rz(theta) Tz(d)`` (modified DH, [human34] Table 1).
    """
    sym = dh_symbols(p, limb, theta_deg)
    t = np.eye(4)
    out = []
    for row in (r for r in dh_table() if r["limb"] == limb):
        al, a, d, th = (_eval(row[k], sym) for k in ("alpha_deg", "a", "d", "theta"))
        t = t @ _rx(math.radians(al)) @ _tr(a, 0.0) @ _rz(math.radians(th)) @ _tr(0.0, d)
        out.append((row["row"], t.copy()))
    return out


@dataclasses.dataclass(frozen=True)
class JointPlacement:
    """Where a limb joint sits at the zero pose, relative to the limb's base frame.

    Attributes:
        name: model joint (``knee_angle_r``).
        anchor_m: point on the joint axis used as the MuJoCo anchor (base frame).
        dh_axis: Table 1's z_i at the zero pose (base frame).
        axis: the model's axis, ``DH_SIGN x dh_axis`` (OpenSim sign).
    """

    name: str
    anchor_m: np.ndarray
    dh_axis: np.ndarray
    axis: np.ndarray


#: Table 1 frame whose origin is the model's anchor of each DH joint (1-based): the femoral
#: rotation (3) and pronation (5) axes run along the segment and their frames sit at its
#: distal end, so the anchor is taken at frame 2 / 4 (the proximal end, on the same axis
#: line); the subtalar frame 6 sits at the MTP, its anchor is the ankle (frame 5, same line).
ANCHOR_FRAME = {"leg": (1, 2, 2, 4, 5, 5, 7), "arm": (1, 2, 2, 4, 4, 6, 7)}


def limb_placements(p: HumanParams, side: str, kind: str) -> tuple[JointPlacement, ...]:
    """The 7 joints of one leg (``kind="leg"``) or arm, from Table 1 at the zero pose."""
    limb = f"{'left' if side == 'l' else 'right'}_{kind}"
    frames = dh_frames(p, limb)  # rows: base->0, 0->1, ..., 6->7, 7->tip
    dofs = names.LEG_DOFS if kind == "leg" else names.ARM_DOFS
    out = []
    for k, dof in enumerate(dofs):
        z = frames[k + 1][1][:3, 2]
        anchor = frames[ANCHOR_FRAME[kind][k]][1][:3, 3]
        sign = DH_SIGN[side][dof]
        out.append(JointPlacement(names.sided(dof, side), anchor.copy(), z.copy(), sign * z))
    return tuple(out)


def limb_tip(p: HumanParams, side: str, kind: str) -> np.ndarray:
    """Toe tip / fingertip (Table 1's last row) at the zero pose, base frame."""
    limb = f"{'left' if side == 'l' else 'right'}_{kind}"
    return dh_frames(p, limb)[-1][1][:3, 3].copy()


# --- mass properties ----------------------------------------------------------------------
@dataclasses.dataclass(frozen=True)
class BodyData:
    """Mass properties of one MuJoCo body, in its own frame (world-aligned at zero pose).

    Attributes:
        name: body.
        mass_kg: mass.
        com_m: COM relative to the body origin (its first joint's anchor).
        inertia_kg_m2: principal moments (x, y, z of the principal frame).
        pitch_rad: rotation of the principal frame about +y (the hindfoot: along the ankle ->
            MTP line), 0 otherwise.
        source: Table 2 row and the mapping used.
    """

    name: str
    mass_kg: float
    com_m: tuple[float, float, float]
    inertia_kg_m2: tuple[float, float, float]
    pitch_rad: float
    source: str


def _vertical(row: Table2Row, com_z: float, name: str, scale: float = 1.0) -> BodyData:
    # Vertical segment: sagittal (Ixx) about x, transverse (Iyy) about y, longitudinal on z.
    return BodyData(
        name,
        row.mass_kg * scale,
        (0.0, 0.0, com_z),
        (row.ixx * scale, row.iyy * scale, row.izz * scale),
        0.0,
        f"[human34] Table 2 {row.segment} (long axis z)",
    )


@functools.lru_cache(maxsize=32)
def body_table(p: HumanParams) -> dict[str, BodyData]:
    """Mass properties of the 17 segments (body name -> :class:`BodyData`)."""
    t = table2()
    out = {
        "pelvis": _vertical(t["Pelvis"], 0.0, "pelvis"),
        # Thorax-abdomen COM from its lower end (the lumbar joint), [D] README.
        "torso": _vertical(t["Thorax_Abdomen"], t["Thorax_Abdomen"].com_m, "torso"),
        "head": _vertical(t["Skull"], p.skull_com_above_neck_m, "head"),
    }
    g = math.radians(p.gamma_deg)
    foot = t["Foot"]
    f_toe = p.toe_mass_fraction
    # Whole-foot COM: Table 2's 0.0989 m from the heel, on the sole direction (x).
    x_foot = -p.heel_length_m + foot.com_m
    mtp = np.array([p.d6_m * math.cos(g), 0.0, -p.d6_m * math.sin(g)])
    toe_com_rel_mtp = np.array([p.toe_length_m / 2.0, 0.0, 0.0])
    x_toe = mtp[0] + toe_com_rel_mtp[0]
    x_hind = (x_foot - f_toe * x_toe) / (1.0 - f_toe)
    hind_com = (x_hind, 0.0, -x_hind * math.tan(g))  # on the ankle -> MTP line
    # Foot lies along x: longitudinal (Izz) on the foot's long axis, sagittal (Ixx) about the
    # medio-lateral axis y, transverse (Iyy) about the third axis (choice, README).
    for side in names.SIDES:
        for seg, row, com_z in (
            ("thigh", t["Thigh"], -t["Thigh"].com_m),
            ("shank", t["Shank"], -t["Shank"].com_m),
            ("upper_arm", t["Upper_Arm"], -t["Upper_Arm"].com_m),
            ("forearm", t["Forearm"], -t["Forearm"].com_m),
            ("hand", t["Hand"], -t["Hand"].com_m),
        ):
            out[names.body(seg, side)] = _vertical(row, com_z, names.body(seg, side))
        for seg, share, com, pitch in (
            ("foot", 1.0 - f_toe, hind_com, g),
            ("toes", f_toe, tuple(toe_com_rel_mtp), 0.0),
        ):
            out[names.body(seg, side)] = BodyData(
                names.body(seg, side),
                foot.mass_kg * share,
                tuple(float(c) for c in com),
                (foot.izz * share, foot.ixx * share, foot.iyy * share),
                pitch,
                f"[human34] Table 2 Foot x {share:g} (long axis x along the foot)",
            )
    return out


def total_mass_kg(p: HumanParams) -> float:
    """Sum of the 17 segment masses."""
    return sum(b.mass_kg for b in body_table(p).values())


@params_dataclass
class HumanInitialState:
    """Initial state: the upright zero pose, soles on the floor, at rest (``initialize``).

    Attributes:
        pelvis_vx_m_s: initial forward velocity of the whole body (a push as an initial
            condition), m/s.
        trunk_lean_deg: initial lumbar extension (deg, OpenSim sign).
        pelvis_height_offset_m: added to the standing pelvis height (m); positive starts the
            model above the floor.
        knee_flexion_deg, elbow_flexion_deg: standing posture (the ``lqr_stand`` reference
            defaults: 5 and 10 deg).
        equilibrium: start in the static equilibrium of the posture (Newton,
            ``controllers.static_equilibrium``); false: the geometric zero pose (all joints 0,
            soles on the floor at the nominal height), which is not an equilibrium.
        perturbation_scale: seeded normal perturbation of ``pelvis_vx_m_s`` (SD 0.02 m/s)
            and ``trunk_lean_deg`` (SD 0.5 deg) at scale 1 (:mod:`biosim.core.randomize`).
    """

    pelvis_vx_m_s: bounded(-2.0, 2.0) = 0.0
    trunk_lean_deg: bounded(-30.0, 30.0) = 0.0
    pelvis_height_offset_m: bounded(-0.01, 0.5) = 0.0
    knee_flexion_deg: bounded(0.0, 30.0) = 5.0
    elbow_flexion_deg: bounded(0.0, 60.0) = 10.0
    equilibrium: Bool = True
    perturbation_scale: PerturbationScale = 0.0

    perturbation_sd: ClassVar[dict[str, float]] = {"pelvis_vx_m_s": 0.02, "trunk_lean_deg": 0.5}
