"""MJCF element names of the C-leg quadruped (used by builder, controllers, tests and configs).

Planar legs are ``back``/``front`` (each lumps a leg pair, [cleg] Sec. 2.1); spatial legs are
``hl``/``hr`` (hind pair) and ``fl``/``fr`` (front pair).
"""

MODEL = "quadruped"
FLOOR = "floor"
TRUNK = "trunk"  # the body ([cleg] Table 2: M, I)
TRUNK_GEOM = "trunk_geom"  # box of the body
#: Contact group of every non-foot geom (trunk box and the link-1 capsules): a fall if it
#: touches the floor.
BODY_GROUP = "body"
ROOT_X = "root_x"  # planar root: slide along world x (m)
ROOT_Z = "root_z"  # planar root: slide along world z (m)
ROOT_PITCH = "root_pitch"  # planar root: hinge about -y, + nose up (rad)
ROOT_FREE = "root"  # spatial root: free joint
TRUNK_SITE = "trunk_com"  # site at the body COM

PLANAR_LEGS = ("back", "front")
SPATIAL_LEGS = ("hl", "hr", "fl", "fr")
# Leg pairs of the bound: a planar leg is the whole pair; spatial legs move in phase.
GROUPS = ("back", "front")
GROUP_OF = {
    "back": "back",
    "front": "front",
    "hl": "back",
    "hr": "back",
    "fl": "front",
    "fr": "front",
}


def link1(leg: str) -> str:
    """Body of link 1 (upper link, on the hip)."""
    return f"link1_{leg}"


def hip(leg: str) -> str:
    """Hip hinge: link 1 relative to the body, + counter-clockwise ([cleg] theta1/theta3)."""
    return f"hip_{leg}"


def knee_mount(leg: str) -> str:
    """Body on the knee hinge carrying the chord slide."""
    return f"c_leg_mount_{leg}"


def knee(leg: str) -> str:
    """Knee hinge: C-link relative to link 1, + counter-clockwise."""
    return f"knee_{leg}"


def c_leg(leg: str) -> str:
    """Body of the C-shaped link 2 (the rolling arc)."""
    return f"c_leg_{leg}"


def chord_slide(leg: str) -> str:
    """Compliance slide: the arc moves toward the knee along its diameter (compression, m)."""
    return f"c_leg_chord_{leg}"


def arc_geom(leg: str, i: int) -> str:
    """i-th capsule of the C arc."""
    return f"c_leg_{leg}_arc{i:02d}"


def link1_geom(leg: str) -> str:
    return f"link1_{leg}_geom"


def hip_motor(leg: str) -> str:
    """Hip torque ([cleg] tau1/tau3), N m per physical leg."""
    return f"hip_{leg}_motor"


def knee_motor(leg: str) -> str:
    """Knee torque on the C-link ([cleg] tau2/tau4), N m per physical leg."""
    return f"knee_{leg}_motor"


def stiffness_actuator(leg: str) -> str:
    """The chord spring: force = -k * ctrl * compression; ctrl is set from the appendage."""
    return f"c_leg_stiffness_{leg}"


def knee_site(leg: str) -> str:
    """Site at the knee (on link 1)."""
    return f"knee_site_{leg}"


def centre_site(leg: str) -> str:
    """Site at the centre of the C circle (on the C-link)."""
    return f"c_leg_centre_{leg}"


def hip_site(leg: str) -> str:
    return f"hip_site_{leg}"


def rim_site(leg: str) -> str:
    """Site on the C at the knee's point of the rim (moves with the arc, not with the knee).

    psi is measured from it: its chord to the contact point is at psi to the C's diameter,
    so psi depends on the C's orientation only, not on the chord compression.
    """
    return f"c_leg_rim_{leg}"


# Test rigs (``builder.build_roll_rig``, ``builder.build_leg_rig``), not part of the robot.
RIG_HOLDER = "rig_holder"
RIG_MOUNT = "rig_mount"
RIG_CARRIAGE = "rig_carriage"
RIG_X = "rig_x"
RIG_Z = "rig_z"
RIG_PITCH = "rig_pitch"
