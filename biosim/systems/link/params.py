"""Parameters of the variable-length link (SI units: m, kg, s, N).

Defaults are the support thigh, link 3 of the twelve-link mechanism of [exo12] (reasons in
README "Parameters"): the rest length is implied by the paper's Table 2, the mass,
COM ratio and inertia come from [deleva1996] scaled to 70 kg (the paper's subject data,
its ref. [20], are not published), and the stiffness is the start value F / dl_max.
"""

from __future__ import annotations

import math
from typing import Annotated

from pydantic import Field, Strict

from biosim.core.schema import FiniteFloat, NonNegativeFloat, PositiveFloat, params_dataclass

Ratio = Annotated[float, Strict(), Field(gt=0, lt=1)]


@params_dataclass
class LinkParams:
    """One link AB of variable length l(t), pinned at its pole A.

    Attributes:
        mass_kg: m. Thigh, 14.16 % of 70 kg ([deleva1996]) [C].
        rest_length_m: l0. [exo12] Table 2, link l3: 0.024 m / 5.09 % = 0.4715 m [D].
        com_ratio: n, COM at n*l from A, held constant as l changes ([exo12] Eq. 2/14).
            1 - 0.4095, the thigh COM 40.95 % from the hip ([deleva1996]) [C].
        inertia_com_kg_m2: I about the COM, perpendicular to the plane of motion, held
            constant ([exo12] Eqs. 17-18: the dI/dl terms are dropped on both sides, README).
            m (0.329 l0)^2, the thigh's sagittal gyration ratio ([deleva1996]) [C].
        stiffness_n_per_m: k of the length spring, generalized force -k (l - l0)
            ([exo12] Eq. 1 with the sign corrected, README). Start value
            F / dl_max = 550 N / 0.024 m [C] (F: the weight above the support thigh, README).
        damping_ratio: zeta of the length mode, c = 2 zeta n sqrt(k m) on l [C].
        hinge_damping_n_m_s_per_rad: viscous damping at the pole; 0 in the paper.
        gravity_m_per_s2: g.
        pivot_height_m: height of the pole A above the floor (display only).
        max_hinge_torque_n_m: |M| limit of the pole motor.
        end_mass_kg: marker mass of the far end B. MuJoCo rejects massless moving bodies; it
            is 1e-6 of m and is part of the reference equations the tests integrate.
        link_body_mass_kg: marker mass of the hinge body, at the pole (no gravity moment).
        coupling_timeconst_s: solref time constant of the equality keeping the COM at n*l;
            must stay above 2 timesteps.
    """

    mass_kg: PositiveFloat = 9.912
    rest_length_m: PositiveFloat = 0.4715
    com_ratio: Ratio = 0.591
    inertia_com_kg_m2: PositiveFloat = 0.2385
    stiffness_n_per_m: PositiveFloat = 22900.0
    damping_ratio: NonNegativeFloat = 0.2
    hinge_damping_n_m_s_per_rad: NonNegativeFloat = 0.0
    gravity_m_per_s2: PositiveFloat = 9.81
    pivot_height_m: PositiveFloat = 1.0
    max_hinge_torque_n_m: PositiveFloat = 100.0
    end_mass_kg: PositiveFloat = 1e-5
    link_body_mass_kg: PositiveFloat = 1e-4
    coupling_timeconst_s: PositiveFloat = 1e-3

    @property
    def length_damping_n_s_per_m(self) -> float:
        """c on the length coordinate l: critical damping of m n^2 l'' + k l = 0 times zeta."""
        return (
            2.0
            * self.damping_ratio
            * self.com_ratio
            * math.sqrt(self.stiffness_n_per_m * self.mass_kg)
        )

    @property
    def pole_inertia_kg_m2(self) -> float:
        """J = I + m n^2 l0^2, the inertia about the pole at rest length ([exo12] Eq. 6)."""
        return self.inertia_com_kg_m2 + self.mass_kg * (self.com_ratio * self.rest_length_m) ** 2


@params_dataclass
class LinkInitialState:
    """Initial state. The angle is from the downward vertical (the paper's phi + 90 deg).

    Attributes:
        hinge_angle_deg: theta(0).
        hinge_rate_deg_per_s: theta'(0).
        length_change_m: l(0) - l0 (deformable only).
        length_rate_m_per_s: l'(0) (deformable only).
    """

    hinge_angle_deg: FiniteFloat = 60.0
    hinge_rate_deg_per_s: FiniteFloat = 0.0
    length_change_m: FiniteFloat = 0.0
    length_rate_m_per_s: FiniteFloat = 0.0
