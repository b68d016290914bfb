"""Parameters of the variable-length link (SI units: m, kg, s, N).

Defaults are the support thigh, link 3 of the twelve-link mechanism of [exo12] (reasons in
README "Parameters"): the rest length is implied by the paper's Table 2, the mass,
COM ratio and inertia come from [deleva1996] scaled to 70 kg (the paper's subject data,
its ref. [20], are not published), and the stiffness is the start value F / dl_max.
"""

from __future__ import annotations

import math
from typing import ClassVar

from biosim.core.randomize import PerturbationScale
from biosim.core.schema import bounded, params_dataclass

Ratio = bounded(1e-3, 0.999)
# Physically meaningful ranges (SI): absurd values are rejected before anything is built.
Mass = bounded(1e-6, 1e4)  # kg
Length = bounded(1e-4, 10.0)  # m
Inertia = bounded(1e-9, 1e4)  # kg m^2
Stiffness = bounded(1e-3, 1e9)  # N/m
Gravity = bounded(1e-3, 1e3)  # m/s^2
Angle = bounded(-3600.0, 3600.0)  # deg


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
            at least 2 timesteps (``check_config`` of the system enforces it).
    """

    mass_kg: Mass = 9.912
    rest_length_m: Length = 0.4715
    com_ratio: Ratio = 0.591
    inertia_com_kg_m2: Inertia = 0.2385
    stiffness_n_per_m: Stiffness = 22900.0
    damping_ratio: bounded(0.0, 100.0) = 0.2
    hinge_damping_n_m_s_per_rad: bounded(0.0, 1e6) = 0.0
    gravity_m_per_s2: Gravity = 9.81
    pivot_height_m: Length = 1.0
    max_hinge_torque_n_m: bounded(1e-6, 1e6) = 100.0
    end_mass_kg: Mass = 1e-5
    link_body_mass_kg: Mass = 1e-4
    coupling_timeconst_s: bounded(1e-6, 1.0) = 1e-3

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
        perturbation_scale: seeded normal perturbation of the fields in ``perturbation_sd``
            (standard deviations at scale 1); 0 = off (README "Randomisation").
    """

    hinge_angle_deg: Angle = 60.0
    hinge_rate_deg_per_s: bounded(-1e5, 1e5) = 0.0
    length_change_m: bounded(-10.0, 10.0) = 0.0
    length_rate_m_per_s: bounded(-1e3, 1e3) = 0.0
    perturbation_scale: PerturbationScale = 0.0

    perturbation_sd: ClassVar[dict[str, float]] = {
        "hinge_angle_deg": 1.0,
        "hinge_rate_deg_per_s": 5.0,
        "length_change_m": 0.001,
    }
