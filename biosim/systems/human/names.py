"""MJCF element names of the 34-DOF human model ([human34] Sec. 2, Table 1).

Joint names are the coordinate names of OpenSim's full-body gait models, signs as there
(README "Joints and signs"); world and zero-pose body frames: x forward, y left, z up.
Bodies (17 segments of Table 2, the foot split into hindfoot and toes):

* ``pelvis`` (free joint ``pelvis``), ``torso`` (thorax-abdomen; lumbar joints), ``head``
  (neck joints);
* per side ``s`` in ``("r", "l")``: ``thigh_s`` (3 hip joints), ``shank_s`` (knee),
  ``foot_s`` (ankle, subtalar), ``toes_s`` (MTP), ``upper_arm_s`` (3 shoulder joints),
  ``forearm_s`` (elbow, pronation), ``hand_s`` (2 wrist joints).
"""

from __future__ import annotations

MODEL = "human"
FLOOR = "floor"
ROOT = "pelvis"  # the free joint and the body it moves

SIDES = ("r", "l")
LEG_DOFS = ("hip_flexion", "hip_adduction", "hip_rotation", "knee_angle", "ankle_angle",
            "subtalar_angle", "mtp_angle")  # fmt: skip
ARM_DOFS = ("arm_flex", "arm_add", "arm_rot", "elbow_flex", "pro_sup", "wrist_flex", "wrist_dev")
LUMBAR = ("lumbar_extension", "lumbar_bending", "lumbar_rotation")
NECK = ("neck_flexion", "neck_bending", "neck_rotation")
#: The four powered orthosis joints of each leg ([human34] Sec. 1).
ORTHOSIS_DOFS = ("hip_flexion", "hip_adduction", "hip_rotation", "knee_angle")
#: The passive spring-loaded AFO joints of each leg.
AFO_DOFS = ("ankle_angle", "subtalar_angle", "mtp_angle")

#: Body of each side-less or sided segment, in tree order (``{s}`` = side).
LEG_BODIES = ("thigh", "shank", "foot", "toes")
ARM_BODIES = ("upper_arm", "forearm", "hand")
#: Which joints each body carries, in order (parent side first).
BODY_JOINTS = {
    "torso": LUMBAR,
    "head": NECK,
    "thigh": LEG_DOFS[:3],
    "shank": LEG_DOFS[3:4],
    "foot": LEG_DOFS[4:6],
    "toes": LEG_DOFS[6:7],
    "upper_arm": ARM_DOFS[:3],
    "forearm": ARM_DOFS[3:5],
    "hand": ARM_DOFS[5:7],
}


def sided(base: str, side: str) -> str:
    """``sided("knee_angle", "r") -> "knee_angle_r"``."""
    return f"{base}_{side}"


def leg_joints(side: str) -> tuple[str, ...]:
    """The 7 leg joints of ``side`` (hip 3, knee, ankle, subtalar, MTP)."""
    return tuple(sided(j, side) for j in LEG_DOFS)


def arm_joints(side: str) -> tuple[str, ...]:
    """The 7 arm joints of ``side`` (shoulder 3, elbow, pronation, wrist 2)."""
    return tuple(sided(j, side) for j in ARM_DOFS)


#: The 34 joint DOF in model (tree) order: both legs, lumbar, neck, both arms.
JOINTS = (
    *leg_joints("r"),
    *leg_joints("l"),
    *LUMBAR,
    *NECK,
    *arm_joints("r"),
    *arm_joints("l"),
)


def orthosis_joints(side: str) -> tuple[str, ...]:
    """The 4 powered joints of ``side``."""
    return tuple(sided(j, side) for j in ORTHOSIS_DOFS)


def afo_joints(side: str) -> tuple[str, ...]:
    """The 3 AFO (passive spring) joints of ``side``."""
    return tuple(sided(j, side) for j in AFO_DOFS)


#: Joints driven by the upper-body servos (the user's voluntary upper body).
UPPER_BODY_JOINTS = (*LUMBAR, *NECK, *arm_joints("r"), *arm_joints("l"))


def motor(joint: str) -> str:
    """Orthosis torque motor on ``joint``."""
    return f"orthosis_{joint}"


def servo(joint: str) -> str:
    """Upper-body torque servo on ``joint``."""
    return f"servo_{joint}"


def body(segment: str, side: str | None = None) -> str:
    """Body name of a segment (``body("thigh", "r") -> "thigh_r"``)."""
    return segment if side is None else f"{segment}_{side}"


def heel(side: str) -> str:
    """Heel contact box of the hindfoot."""
    return f"heel_{side}"


def forefoot(side: str) -> str:
    """Forefoot (metatarsal) contact box of the hindfoot."""
    return f"forefoot_{side}"


def toe_pad(side: str) -> str:
    """Toe contact box of the toes body (after the MTP joint)."""
    return f"toe_pad_{side}"


def foot_geoms(side: str) -> tuple[str, str, str]:
    """The three contact geoms of one foot (group ``foot_<side>``)."""
    return heel(side), forefoot(side), toe_pad(side)


def segment_geom(body_name: str) -> str:
    """Drawn (and floor-colliding) capsule of a body."""
    return f"{body_name}_geom"


def foot_group(side: str) -> str:
    """Contact group of one foot."""
    return f"foot_{side}"


def hand_group(side: str) -> str:
    """Contact group of one hand."""
    return f"hand_{side}"


#: Contact group of every other segment: any floor contact of it is a fall.
BODY_GROUP = "body"


#: Site at the toe tip and at the heel of each foot (DH "toe" point, heel end).
def toe_tip(side: str) -> str:
    """Site at the toe tip (the DH ``7->toe`` point)."""
    return f"toe_tip_{side}"


def heel_site(side: str) -> str:
    """Site at the back of the heel (sole level)."""
    return f"heel_end_{side}"


#: Body-weight-support harness motor (vertical force on the pelvis free joint).
HARNESS = "harness_bws"


def stabiliser(axis: str) -> str:
    """Pelvis stabiliser motor on the free joint's ``y``, ``roll``, ``pitch`` or ``yaw``."""
    return f"stabiliser_{axis}"
