"""Parameters of the centipede limb, units mm, g, s (force g mm/s^2 = 1e-6 N).

Defaults are 000_4615f409040da4ed.txt Table 2 (link lengths, segment masses, stiffnesses
K_a..K_h, segment dampings, W, dt) as digested in ``shared/SYSTEMS.md`` section 1.2; what the
paper does not give (attachment offsets, input force range, controller settings) is marked [C].
The appendix muscle tables are data files, loaded by :mod:`biosim.systems.centipede.muscles`.
"""

from __future__ import annotations

from biosim.config import (
    Bool,
    FiniteFloat,
    NonNegativeFloat,
    PositiveFloat,
    PositiveInt,
    Str,
    params_dataclass,
)

SEGMENT_KEYS = ("coxa", "prefemur", "femur", "tibia", "tarsus")
LETTERS = ("a", "b", "c", "d", "e", "f", "g", "h")


@params_dataclass
class CentipedeParams:
    """The limb of 000 Eq. 3 with the passive muscle network of Table 2 (mm, g, s).

    Attributes:
        l1_mm..l4_mm: link lengths. 000 Table 2.
        m0_g..m4_g: coxa, prefemur, femur, tibia, tarsus masses. 000 Table 2 (mapping to
            segments: SYSTEMS.md 1.2, every C_i = 2 sqrt(K* m_i)).
        k_a..k_h: stiffness of the reduced-network elements a..h, g/s^2. 000 Table 2 (unit
            printed for K_a only). Letter -> tendon map: :data:`muscles.CLASS_LETTER` [C].
        c_coxa..c_tarsus: per-segment damping, g/s. 000 Table 2. Each tendon takes the damping
            of the segment it inserts into (its distal end) [C].
        amplitude_w_mm: W of the muscle response l(t) = W e^(lambda t). 000 Table 2.
        gravity_mm_per_s2: |g| along -y (the paper's elevation axis). 0 by default: the
            paper's muscle equations are homogeneous (SYSTEMS.md 1.6).
        attachment_offset_mm: distance of every passive muscle's line from the joint axis it
            crosses first (the lever arm), since the paper gives r - q but not q [C]; sets
            the joint-level damping ratio (see README).
        input_insertion_mm: (lateral, dorsal, distal) offset of the lev.tr.a insertion on
            the prefemur; lev.tr.b mirrors the lateral part [C].
        max_tension: upper end of the input actuators' range (g mm/s^2).
        inputs_push: allow negative input tension, range [-max_tension, max_tension]. Off by
            default: a muscle only pulls, range [0, max_tension]. On is the paper's signed
            force law (its spring-damper element and f = m l'' act both ways), README
            "Pull-only".
        segment_radius_mm: drawn radius of the links (display only).
    """

    l1_mm: PositiveFloat = 1.1418
    l2_mm: PositiveFloat = 1.1115
    l3_mm: PositiveFloat = 0.8658
    l4_mm: PositiveFloat = 1.4119
    m0_g: PositiveFloat = 2.0
    m1_g: PositiveFloat = 2.0
    m2_g: PositiveFloat = 2.5
    m3_g: PositiveFloat = 1.7
    m4_g: PositiveFloat = 1.0
    k_a: PositiveFloat = 20.0
    k_b: PositiveFloat = 10.0
    k_c: PositiveFloat = 11.0
    k_d: PositiveFloat = 10.0
    k_e: PositiveFloat = 5.0
    k_f: PositiveFloat = 9.0
    k_g: PositiveFloat = 9.0
    k_h: PositiveFloat = 9.0
    c_coxa: PositiveFloat = 26.698
    c_prefemur: PositiveFloat = 26.698
    c_femur: PositiveFloat = 29.85
    c_tibia: PositiveFloat = 24.615
    c_tarsus: PositiveFloat = 18.879
    amplitude_w_mm: PositiveFloat = 2.0
    gravity_mm_per_s2: NonNegativeFloat = 0.0
    attachment_offset_mm: PositiveFloat = 1.0
    input_insertion_mm: tuple[FiniteFloat, FiniteFloat, FiniteFloat] = (0.6, 0.3, 0.2)
    max_tension: PositiveFloat = 600.0
    inputs_push: Bool = False
    segment_radius_mm: PositiveFloat = 0.06

    @property
    def links_mm(self) -> tuple[float, float, float, float]:
        """(l1, l2, l3, l4)."""
        return (self.l1_mm, self.l2_mm, self.l3_mm, self.l4_mm)

    @property
    def limb_length_mm(self) -> float:
        """l1 + l2 + l3 + l4 = 4.5310 mm (000 Table 2)."""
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
        """K* = C_i^2 / (4 m_i): stiffness making segment i exactly critical (SYSTEMS.md 1.2)."""
        return self.dampings[segment] ** 2 / (4.0 * self.masses_g[segment])

    def decay_rate(self, segment: str) -> float:
        """lambda_i = -C_i / (2 m_i) (1/s), the double root of the critical element (000 Def. 2)."""
        return -self.dampings[segment] / (2.0 * self.masses_g[segment])


@params_dataclass
class CentipedeInitialState:
    """Initial joint angles (rad) and rates; the elements variant uses the element fields.

    Attributes:
        phi_rad: (phi0..phi4) at t = 0.
        phi_rate_rad_per_s: their rates.
        element_elongation_mm: l(0) of every isolated element (000 Table 2: W = 2 mm).
        element_rate_from_lambda: l'(0) = lambda_i l(0), the paper's l(t) = W e^(lambda t).
    """

    phi_rad: tuple[FiniteFloat, FiniteFloat, FiniteFloat, FiniteFloat, FiniteFloat] = (
        0.0,
        0.0,
        0.0,
        0.0,
        0.0,
    )
    phi_rate_rad_per_s: tuple[FiniteFloat, FiniteFloat, FiniteFloat, FiniteFloat, FiniteFloat] = (
        0.0,
        0.0,
        0.0,
        0.0,
        0.0,
    )
    element_elongation_mm: FiniteFloat = 2.0
    element_rate_from_lambda: Bool = True


@params_dataclass
class ForceLawConfig:
    """Section 5.2 force law on the two inputs, shared by the tracking controllers.

    f = f_model + m_in (-l''_ref) + kp (l - l_ref) + kd (l' - l'_ref), clipped to the
    actuators' ctrlrange ([0, max_tension] unless ``inputs_push``).
    f_model holds the limb against its passive network and inertia at the reference
    (``mj_inverse`` on a scratch copy of the model); m_in l'' is the paper's muscle-mass law
    with m1 = m2 = m0 (Theorem 1 attaches both inputs to m0, SYSTEMS.md 1.6).

    Attributes:
        kp_per_s2: length feedback, g mm/s^2 per mm = g/s^2.
        kd_per_s: rate feedback, g/s.
        muscle_mass_g: m1 = m2 of the force law.
        model_feedforward: add f_model.
    """

    kp_per_s2: NonNegativeFloat = 3000.0
    kd_per_s: NonNegativeFloat = 60.0
    muscle_mass_g: NonNegativeFloat = 2.0
    model_feedforward: Bool = True


@params_dataclass
class GaitConfig:
    """The paper's recursive pipeline (000 Sec. 5) tracking the 9-point gait loop.

    Attributes:
        cycle_s: duration of one gait cycle [C] (the paper does not state it). 8 s: pulling
            muscles cannot return the over-damped limb faster than its slow passive roots
            (~0.33 /s); the paper's signed force law tracks a 2 s cycle (README "Pull-only").
        points_file: CSV of the 9 loop points in the package's ``data/`` folder.
        ik_tolerance: relative tip error that stops the IK recursion (eps_p, SYSTEMS.md 1.6).
        ik_max_iterations: cap per control tick.
        ik_damping_mm: mu of the damped pseudo-inverse J^T (J J^T + mu^2 I)^-1.
        fd_step_s: step h of the finite differences of the references (000 Table 2: dt).
        force: the section 5.2 force law.
    """

    cycle_s: PositiveFloat = 8.0
    points_file: Str = "gait_loop_points.csv"
    ik_tolerance: PositiveFloat = 1e-6
    ik_max_iterations: PositiveInt = 50
    ik_damping_mm: NonNegativeFloat = 1e-3
    fd_step_s: PositiveFloat = 0.01
    force: ForceLawConfig = ForceLawConfig()


@params_dataclass
class InputLengthsConfig:
    """Prescribed input shortenings (000 Figs. 9-10): l_ref = l_rest - A (1 - cos 2 pi f t)/2.

    Attributes:
        shortening_a_mm, shortening_b_mm: peak shortening A of lev.tr.a and lev.tr.b.
        phase_b_rad: phase lag of lev.tr.b.
        frequency_hz: f.
        fd_step_s: step h of the finite differences of the references.
        force: the section 5.2 force law.
    """

    shortening_a_mm: NonNegativeFloat = 0.06
    shortening_b_mm: NonNegativeFloat = 0.01
    phase_b_rad: FiniteFloat = 1.5707963267948966
    frequency_hz: PositiveFloat = 0.5
    fd_step_s: PositiveFloat = 0.01
    force: ForceLawConfig = ForceLawConfig()


@params_dataclass
class InputStepConfig:
    """Open-loop tension step on the inputs (000 Fig. 11).

    Attributes:
        step_time_s: when the step is applied.
        tension_a, tension_b: tensions after the step (g mm/s^2).
    """

    step_time_s: NonNegativeFloat = 0.1
    tension_a: NonNegativeFloat = 30.0
    tension_b: NonNegativeFloat = 0.0
