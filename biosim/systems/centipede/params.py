"""Parameters of the centipede limb, units mm, g, s (force g mm/s^2 = 1e-6 N).

Defaults are [centipede] Table 2 (link lengths, segment masses, stiffnesses
K_a..K_h, segment dampings, W, dt); what the
paper does not give (attachment offsets, input force range, controller settings) is marked [C].
The appendix muscle tables are data files, loaded by :mod:`biosim.systems.centipede.muscles`.
"""

from __future__ import annotations

from typing import ClassVar, Literal

from biosim.core.randomize import PerturbationScale
from biosim.core.schema import Bool, bounded, params_dataclass

SEGMENT_KEYS = ("coxa", "prefemur", "femur", "tibia", "tarsus")
LETTERS = ("a", "b", "c", "d", "e", "f", "g", "h")

# Physically meaningful ranges in the limb's units (mm, g, s): absurd values are rejected
# before anything is built. 1 g/s^2 = 1e-3 N/m; 1 g mm/s^2 = 1e-6 N.
Length = bounded(1e-3, 1e3)  # mm: 1 um .. 1 m
Mass = bounded(1e-6, 1e4)  # g: 1 ug .. 10 kg
Stiffness = bounded(1e-3, 1e12)  # g/s^2: 1e-6 .. 1e9 N/m
Damping = bounded(1e-6, 1e9)  # g/s
Offset = bounded(-100.0, 100.0)  # mm
Angle = bounded(-100.0, 100.0)  # rad
Rate = bounded(-1e4, 1e4)  # rad/s


@params_dataclass
class CentipedeParams:
    """The limb of [centipede] Eq. 3 with the passive muscle network of Table 2 (mm, g, s).

    Attributes:
        l1_mm..l4_mm: link lengths. [centipede] Table 2.
        m0_g..m4_g: coxa, prefemur, femur, tibia, tarsus masses. [centipede] Table 2 (mapping to
            segments derived, README: every C_i = 2 sqrt(K* m_i)).
        k_a..k_h: stiffness of the reduced-network elements a..h, g/s^2. [centipede] Table 2 (unit
            printed for K_a only). Letter -> tendon map: :data:`muscles.CLASS_LETTER` [C].
        c_coxa..c_tarsus: per-segment damping, g/s. Table 2. Each tendon takes the damping
            of the segment it inserts into (its distal end) [C].
        amplitude_w_mm: W of the muscle response l(t) = W e^(lambda t). [centipede] Table 2.
        gravity_mm_per_s2: |g| along -y (the paper's elevation axis). 0 by default: the
            paper's muscle equations are homogeneous [C].
        attachment_offset_mm: distance of every passive muscle's line from the joint axis it
            crosses first (the lever arm), since the paper gives r - q but not q [C]; sets
            the joint-level damping ratio (see README).
        muscle_placement: where each muscle's rest vector r - q sits (the paper gives r - q
            only) [C]. ``lever`` (default; the validated mechanics): its middle at the centre
            of the joints it crosses, ``attachment_offset_mm`` off the first crossed axis;
            ends up to 1.6 mm outside the drawn limb. ``inside``: each vector translated so
            that both ends lie on or inside the capped envelopes of its two segments, with
            the largest lever arm (inputs: nearest ``input_insertion_mm``); 8 long muscles
            cannot fit and keep their least residual. README "Muscle placement".
        input_insertion_mm: (lateral, dorsal, distal) offset of the lev.tr.a insertion on
            the prefemur; lev.tr.b mirrors the lateral part [C].
        max_tension: upper end of the input actuators' range (g mm/s^2).
        inputs_push: allow negative input tension, range [-max_tension, max_tension]. Off by
            default: a muscle only pulls, range [0, max_tension]. On is the paper's signed
            force law (its spring-damper element and f = m l'' act both ways), README
            "Pull-only".
        segment_radius_mm: radius in the links' thin-rod inertia (m r^2/4, m r^2/2) and the
            coxa's sphere inertia (radius 2r); no longer the drawn radius.
        envelope_max_radius_mm: cap on the drawn radius of the coxa sphere and the link
            capsules (display only) [C]: each is drawn just large enough to hold its muscle
            ends, at most this (0.5 mm: a 1 mm thick segment on the 4.5 mm limb), README
            "Muscles -> tendons".
        draw_passive_tendons: draw the 43 passive muscles (display only). Off puts them in
            tendon group 3, which MuJoCo does not draw by default, so the video shows the
            two input muscles (red) alone; the physics is unchanged.
    """

    l1_mm: Length = 1.1418
    l2_mm: Length = 1.1115
    l3_mm: Length = 0.8658
    l4_mm: Length = 1.4119
    m0_g: Mass = 2.0
    m1_g: Mass = 2.0
    m2_g: Mass = 2.5
    m3_g: Mass = 1.7
    m4_g: Mass = 1.0
    k_a: Stiffness = 20.0
    k_b: Stiffness = 10.0
    k_c: Stiffness = 11.0
    k_d: Stiffness = 10.0
    k_e: Stiffness = 5.0
    k_f: Stiffness = 9.0
    k_g: Stiffness = 9.0
    k_h: Stiffness = 9.0
    c_coxa: Damping = 26.698
    c_prefemur: Damping = 26.698
    c_femur: Damping = 29.85
    c_tibia: Damping = 24.615
    c_tarsus: Damping = 18.879
    amplitude_w_mm: Length = 2.0
    gravity_mm_per_s2: bounded(0.0, 1e6) = 0.0
    attachment_offset_mm: bounded(1e-3, 100.0) = 1.0
    muscle_placement: Literal["lever", "inside"] = "lever"
    input_insertion_mm: tuple[Offset, Offset, Offset] = (0.6, 0.3, 0.2)
    max_tension: bounded(1e-6, 1e12) = 600.0
    inputs_push: Bool = False
    segment_radius_mm: bounded(1e-4, 10.0) = 0.06
    envelope_max_radius_mm: bounded(0.05, 10.0) = 0.5
    draw_passive_tendons: Bool = True

    @property
    def links_mm(self) -> tuple[float, float, float, float]:
        """(l1, l2, l3, l4)."""
        return (self.l1_mm, self.l2_mm, self.l3_mm, self.l4_mm)

    @property
    def limb_length_mm(self) -> float:
        """l1 + l2 + l3 + l4 = 4.5310 mm ([centipede] Table 2)."""
        return sum(self.links_mm)

    @property
    def masses_g(self) -> dict[str, float]:
        """Segment masses keyed by segment name."""
        m = (self.m0_g, self.m1_g, self.m2_g, self.m3_g, self.m4_g)
        return dict(zip(SEGMENT_KEYS, m, strict=True))

    @property
    def dampings(self) -> dict[str, float]:
        """Segment dampings C_i (g/s) keyed by segment name."""
        c = (self.c_coxa, self.c_prefemur, self.c_femur, self.c_tibia, self.c_tarsus)
        return dict(zip(SEGMENT_KEYS, c, strict=True))

    @property
    def stiffness(self) -> dict[str, float]:
        """K_a..K_h (g/s^2) keyed by letter."""
        return {x: getattr(self, f"k_{x}") for x in LETTERS}

    def critical_stiffness(self, segment: str) -> float:
        """K* = C_i^2 / (4 m_i): stiffness making segment i exactly critical (derived)."""
        return self.dampings[segment] ** 2 / (4.0 * self.masses_g[segment])

    def decay_rate(self, segment: str) -> float:
        """lambda_i = -C_i / (2 m_i) (1/s), the double root of the critical element (Def. 2)."""
        return -self.dampings[segment] / (2.0 * self.masses_g[segment])


@params_dataclass
class CentipedeInitialState:
    """Initial joint angles (rad) and rates; the elements variant uses the element fields.

    Attributes:
        phi_rad: (phi0..phi4) at t = 0.
        phi_rate_rad_per_s: their rates.
        element_elongation_mm: l(0) of every isolated element ([centipede] Table 2: W = 2 mm).
        element_rate_from_lambda: l'(0) = lambda_i l(0), the paper's l(t) = W e^(lambda t).
        perturbation_scale: seeded normal perturbation of the fields in ``perturbation_sd``
            (standard deviations at scale 1); 0 = off (README "Randomisation").
    """

    phi_rad: tuple[Angle, Angle, Angle, Angle, Angle] = (
        0.0,
        0.0,
        0.0,
        0.0,
        0.0,
    )
    phi_rate_rad_per_s: tuple[Rate, Rate, Rate, Rate, Rate] = (
        0.0,
        0.0,
        0.0,
        0.0,
        0.0,
    )
    element_elongation_mm: bounded(-100.0, 100.0) = 2.0
    element_rate_from_lambda: Bool = True
    perturbation_scale: PerturbationScale = 0.0

    perturbation_sd: ClassVar[dict[str, float]] = {
        "phi_rad": 0.005,
        "phi_rate_rad_per_s": 0.05,
        "element_elongation_mm": 0.05,
    }
