"""MJCF element names of the centipede limb, in the paper's terms (Eq. 3, Appendix A)."""

MODEL = "centipede"

# Bodies. The trunk is a fixed frame that holds the paper's (x, y, z) axes: y is elevation.
TRUNK = "trunk"
COXA = "coxa"  # m0, at the origin, rotates with phi0
PREFEMUR = "prefemur"  # link l1, mass m1
FEMUR = "femur"  # link l2, mass m2
TIBIA = "tibia"  # link l3, mass m3
TARSUS = "tarsus"  # link l4, mass m4
SEGMENTS = (COXA, PREFEMUR, FEMUR, TIBIA, TARSUS)

# Joints ([centipede] Eq. 3): phi0 about the vertical y axis, phi1..phi4 in the leg plane.
PHI = ("phi0", "phi1", "phi2", "phi3", "phi4")

TIP = "tip"  # site at the end of l4
ORIGIN = "coxa_centre"  # site at the origin of the paper's frame

# The two input muscles ([centipede] Sec. 3: lev.tr.a = l1, lev.tr.b = l2) and their actuators.
LEV_TR_A = "lev_tr_a"
LEV_TR_B = "lev_tr_b"
INPUTS = (LEV_TR_A, LEV_TR_B)
ACTUATORS = ("lev_tr_a_tension", "lev_tr_b_tension")

# Drawn geometry.
TRUNK_GEOM = "trunk_geom"
COXA_GEOM = "coxa_geom"


def segment_geom(seg: str) -> str:
    """Capsule drawing one limb segment."""
    return f"{seg}_geom"


# Variant "elements": the isolated muscle elements of Definition 2, one per segment.
def element_body(seg: str) -> str:
    """Mass m_i of segment ``seg``'s muscle element."""
    return f"element_{seg}"


def element_slide(seg: str) -> str:
    """Elongation l(t) of the element (mm)."""
    return f"element_{seg}_elongation"


def element_tendon(seg: str) -> str:
    """The element's spring-damper tendon."""
    return f"element_{seg}_muscle"


def element_anchor(seg: str) -> str:
    """Fixed end of the element's tendon."""
    return f"element_{seg}_anchor"


def element_insertion(seg: str) -> str:
    """Moving end of the element's tendon (on the element body)."""
    return f"element_{seg}_insertion"


def element_geom(seg: str) -> str:
    """Sphere drawing the element's mass."""
    return f"element_{seg}_geom"


def tendon_name(muscle: str) -> str:
    """MJCF tendon name of a muscle: ``lev.tr.a`` -> ``lev_tr_a``, ``pr.ta_E`` -> ``pr_ta_E``."""
    return muscle.replace(".", "_")


def origin_site(muscle: str) -> str:
    """Site at the muscle's start point q ([centipede] Appendix A: the vector is r - q)."""
    return f"{tendon_name(muscle)}_q"


def insertion_site(muscle: str) -> str:
    """Site at the muscle's end point r."""
    return f"{tendon_name(muscle)}_r"
