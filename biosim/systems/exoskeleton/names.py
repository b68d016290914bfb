"""MJCF element names of the twelve-link exoskeleton ([exo12] Fig. 4).

Link i (1..12) has hinge ``phi<i>`` (its rotation relative to its MuJoCo parent; the paper's
absolute angle phi_i is the recorded signal ``phi_abs``) and, in the deformable variant, the
length slide ``len<i>`` carrying l_i - l0_i. The other element names follow from the link's
short name (``foot_s``, ``shank_s`` ... ``body_2``).
"""

MODEL = "exoskeleton"
FLOOR = "floor"

#: Short names of links 1..12 in the paper's numbering ([exo12] Fig. 4): s = support leg,
#: w = swing leg; arms 8-9 hang from body 1 (link 7), arms 10-11 from body 2 (link 12).
LINKS = (
    "foot_s",  # 1  O1 -> A1 (toe to ankle), pinned at the toe O1
    "shank_s",  # 2  A1 -> B1
    "thigh_s",  # 3  B1 -> C
    "thigh_w",  # 4  B2 -> C (built from C down)
    "shank_w",  # 5  A2 -> B2 (built from B2 down)
    "foot_w",  # 6  O2 -> A2 (built from A2 to the toe)
    "body_1",  # 7  C -> G1
    "upper_arm_1",  # 8  D1 -> E1 (D1 = G1)
    "forearm_1",  # 9  E1 -> F1 (forearm + hand)
    "upper_arm_2",  # 10 D2 -> E2 (D2 = G2)
    "forearm_2",  # 11 E2 -> F2
    "body_2",  # 12 C -> G2
)
N_LINKS = len(LINKS)
#: Links the paper builds from their distal end toward the hip (their MuJoCo direction is
#: the paper's + pi and their COM is (1 - n) l from the MuJoCo joint).
REVERSED = (4, 5, 6)


def hinge(i: int) -> str:
    """Hinge of link ``i`` (1-based), relative to its MuJoCo parent (rad)."""
    return f"phi{i}"


def length_slide(i: int) -> str:
    """Length change l_i - l0_i of link ``i`` (m); deformable variant only."""
    return f"len{i}"


def body(i: int) -> str:
    """Hinge body of link ``i`` at its MuJoCo proximal end."""
    return LINKS[i - 1]


def com_body(i: int) -> str:
    """Body carrying link ``i``'s mass and inertia (deformable variant)."""
    return f"{LINKS[i - 1]}_com"


def com_slide(i: int) -> str:
    """COM slide of link ``i``: n (l - l0) in MuJoCo's direction; carries the spring."""
    return f"{LINKS[i - 1]}_com_slide"


def end_body(i: int) -> str:
    """Distal end of link ``i`` (deformable variant); children hang from it."""
    return f"{LINKS[i - 1]}_end"


def coupling(i: int) -> str:
    """Equality keeping link ``i``'s COM at n l."""
    return f"{LINKS[i - 1]}_length_coupling"


def end_site(i: int) -> str:
    """Site at the MuJoCo distal end of link ``i``."""
    return f"{LINKS[i - 1]}_end_site"


def start_site(i: int) -> str:
    """Site at the MuJoCo proximal end of link ``i`` (at its hinge)."""
    return f"{LINKS[i - 1]}_start_site"


def motor(i: int) -> str:
    """Hinge motor of link ``i``: the paper's control moment M_i (N m)."""
    return f"M{i}"
