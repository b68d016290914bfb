"""MJCF element names of the children's lower-body chain ([child] Sec. III, Eqs. 23-24).

The paper's 16 revolute joints A..P form one open chain from the left (stance) foot, which is
fixed to the ground, through the pelvis to the right foot. Each joint's MuJoCo child body
is the segment it moves (the chain is built foot to foot, so on the left leg the child is
the *proximal* segment). Axis mapping, world axes x forward, y left, z up, all angles 0 =
upright standing (README "Model"):

====== ===================== ====== ==========================================
letter joint                 axis   segment after it (MuJoCo child body)
====== ===================== ====== ==========================================
A      ``toe_l``             y      ``foot_l`` (left foot; carries the foot mass)
B      ``subtalar_l``        x      ``hindfoot_l`` (marker)
C      ``ankle_angle_l``     y      ``shank_l``
D      ``knee_adduction_l``  x      ``knee_l`` (marker, 5 mm knee offset L_4)
E      ``knee_angle_l``      y      ``thigh_l``
F      ``hip_rotation_l``    z      ``hip_rot_l`` (marker, 5 mm offset L_6)
G      ``hip_adduction_l``   x      ``hip_add_l`` (marker, 5 mm offset L_7)
H      ``hip_flexion_l``     y      ``pelvis`` (L_8; carries head + trunk + arms)
I      ``hip_flexion_r``     y      ``hip_flex_r`` (marker, 5 mm offset L_9)
J      ``hip_adduction_r``   x      ``hip_add_r`` (marker, 5 mm offset L_10)
K      ``hip_rotation_r``    z      ``thigh_r``
L      ``knee_angle_r``      y      ``knee_r`` (marker, 5 mm knee offset L_12)
M      ``knee_adduction_r``  x      ``shank_r``
N      ``ankle_angle_r``     y      ``foot_r`` (right foot; carries the foot mass)
O      ``subtalar_r``        x      ``midfoot_r`` (marker)
P      ``toe_r``             y      ``toes_r`` (marker, toe link L_16 to the tip R)
====== ===================== ====== ==========================================
"""

MODEL = "child"
FLOOR = "floor"

#: The paper's joint letters in chain order ([child] Eqs. 23-24, 43-51).
LETTERS = tuple("ABCDEFGHIJKLMNOP")

#: Joint names in chain order (letter A first).
JOINTS = (
    "toe_l",
    "subtalar_l",
    "ankle_angle_l",
    "knee_adduction_l",
    "knee_angle_l",
    "hip_rotation_l",
    "hip_adduction_l",
    "hip_flexion_l",
    "hip_flexion_r",
    "hip_adduction_r",
    "hip_rotation_r",
    "knee_angle_r",
    "knee_adduction_r",
    "ankle_angle_r",
    "subtalar_r",
    "toe_r",
)

#: MuJoCo child body of each joint, same order.
BODIES = (
    "foot_l",
    "hindfoot_l",
    "shank_l",
    "knee_l",
    "thigh_l",
    "hip_rot_l",
    "hip_add_l",
    "pelvis",
    "hip_flex_r",
    "hip_add_r",
    "thigh_r",
    "knee_r",
    "shank_r",
    "foot_r",
    "midfoot_r",
    "toes_r",
)

#: Table I's columns, in the order the gait tables use.
SAGITTAL = ("hip", "knee", "ankle")

#: Site at the right toe tip R (end of L_16) and at the left toe tip O_T (start of L_O1).
TOE_TIP_R = "toe_tip_r"
TOE_TIP_L = "toe_tip_l"
#: Site at the HAT centre of mass on the pelvis.
HAT_COM = "hat_com"


def joint(letter: str) -> str:
    """Joint name of the paper's point ``letter`` (``"M"`` -> ``knee_adduction_r``)."""
    return JOINTS[LETTERS.index(letter)]


def body(letter: str) -> str:
    """MuJoCo child body of joint ``letter``."""
    return BODIES[LETTERS.index(letter)]


def hip(leg: str) -> str:
    """Hip flexion joint of ``leg`` (``"l"`` or ``"r"``), rad, flexion +."""
    return f"hip_flexion_{leg}"


def knee(leg: str) -> str:
    """Knee flexion joint of ``leg``, rad, flexion +."""
    return f"knee_angle_{leg}"


def ankle(leg: str) -> str:
    """Ankle joint of ``leg``, rad, plantarflexion + (README: the paper's sign is a choice)."""
    return f"ankle_angle_{leg}"


def sagittal(leg: str) -> tuple[str, str, str]:
    """(hip, knee, ankle) joints of ``leg``, in Table I's column order."""
    return hip(leg), knee(leg), ankle(leg)


def motor(joint_name: str) -> str:
    """Hinge motor on a sagittal joint (N m)."""
    return f"{joint_name}_motor"


def end_site(body_name: str) -> str:
    """Site at the distal end of a body's link (the next joint's point)."""
    return f"{body_name}_end"


# --- Devices on the right knee (README "Devices") ---------------------------------------
#: Orthosis: the pulley on the knee axis (a wrapping cylinder on ``knee_r``), the two cables
#: (spatial tendons), their spools (slide joints on the thigh cuff) and the cable motors.
PULLEY = "orthosis_pulley"
CABLES = ("cable_flexion", "cable_extension")


def spool_body(cable: str) -> str:
    """Body at the motor end of ``cable`` (slides along the thigh)."""
    return f"{cable}_spool"


def spool_joint(cable: str) -> str:
    """Slide joint of ``cable``'s spool (m, + = cable paid in by the motor: tension up)."""
    return f"{cable}_spool_slide"


def cable_motor(cable: str) -> str:
    """Motor pulling ``cable``'s spool (N, pull only)."""
    return f"{cable}_motor"


#: Prosthesis rig: absorber piston body and slide (m, + = compression), the cam coupling
#: (a joint equality) and the right-hip position servo.
ABSORBER_BODY = "absorber_piston"
ABSORBER = "absorber_slide"
CAM = "cam_coupling"
HIP_SERVO = "hip_flexion_r_servo"


# --- Free-floating variant (README "Variant free") ---------------------------------------
#: The pelvis's free joint, the two sole boxes (the only colliding geoms) and the contact
#: groups they form.
FREE_JOINT = "pelvis_free"
FREE_BODIES = ("pelvis", "thigh_l", "shank_l", "foot_l", "thigh_r", "shank_r", "foot_r")


def sole(leg: str) -> str:
    """Sole box geom of ``leg``'s foot (the foot's contact geometry)."""
    return f"sole_{leg}"


def foot_group(leg: str) -> str:
    """Contact group of ``leg``'s foot (``foot_l``, ``foot_r``)."""
    return f"foot_{leg}"
