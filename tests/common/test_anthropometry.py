"""Anthropometric tables: data integrity, published scaled values, scaling laws, validation.

[human34] is "A comprehensive human-body dynamic model towards the development of a powered
exoskeleton for paraplegics"; its Table 2 applies de Leva's (1996) female table to a 63 kg
subject and prints segment masses (kg, 3 decimals), lengths and radii of gyration (m, 4
decimals) and inertias (kg m^2, 4 decimals).
"""

from __future__ import annotations

import dataclasses
import math

import pytest

from biosim.common.anthropometry import (
    AnthropometricTable,
    ScaledSegment,
    load_table,
    scale_to_subject,
    total_mass_kg,
)

TABLES = ("deleva_female", "deleva_male", "jensen_child")
TRUNK_PARTS = ("upper_trunk", "middle_trunk", "lower_trunk")
G = 9.81  # m/s^2, as in the hand calculation of the child test


def _partition_sum(table: AnthropometricTable) -> float:
    return sum(r.mass_fraction * r.count for r in table.rows if r.whole_body)


# --- data integrity -------------------------------------------------------------------------


@pytest.mark.parametrize(
    ("name", "printed_pct"), [("deleva_male", 100.00), ("deleva_female", 99.99)]
)
def test_deleva_partition_sums_to_one_within_printed_rounding(name, printed_pct):
    total = _partition_sum(load_table(name))
    # de Leva prints 2 decimals of %; his female partition sums to 99.99 %.
    assert abs(total * 100.0 - 100.0) <= 0.02
    assert total * 100.0 == pytest.approx(printed_pct, abs=1e-9)


def test_deleva_partition_is_head_trunk_and_two_of_each_limb_segment():
    for name in ("deleva_female", "deleva_male"):
        t = load_table(name)
        part = {r.name: r.count for r in t.rows if r.whole_body}
        limbs = ("upper_arm", "forearm", "hand", "thigh", "shank", "foot")
        assert part == {"head": 1, "trunk": 1, **dict.fromkeys(limbs, 2)}
        assert all(not t.row(p).whole_body for p in TRUNK_PARTS)


def test_jensen_rescaled_partition_sums_to_exactly_one():
    t = load_table("jensen_child")
    assert _partition_sum(t) == pytest.approx(1.0, abs=1e-12)
    # The published 6-year-old fractions sum to 100.2 %: each is divided by 1.002.
    assert t.row("head_neck").mass_fraction == pytest.approx(0.182 / 1.002, rel=1e-12)
    assert t.row("shank").mass_fraction == pytest.approx(0.046 / 1.002, rel=1e-12)


@pytest.mark.parametrize("name", ["deleva_female", "deleva_male"])
def test_trunk_subrows_sum_to_trunk_row(name):
    t = load_table(name)
    trunk = t.row("trunk")
    parts = [t.row(p) for p in TRUNK_PARTS]
    assert sum(p.mass_fraction for p in parts) == pytest.approx(trunk.mass_fraction, abs=1e-12)
    # The sub-rows chain SUPR-XYPH-OMPH-MIDH, so their lengths also add up to SUPR-MIDH.
    assert sum(p.length_m for p in parts) == pytest.approx(trunk.length_m, abs=1e-9)
    assert (parts[0].proximal, parts[-1].distal) == (trunk.proximal, trunk.distal)
    assert all(a.distal == b.proximal for a, b in zip(parts, parts[1:], strict=False))


def test_male_fractions_match_de_leva_table_4():
    t = load_table("deleva_male")
    expected_pct = {
        "foot": 1.37,
        "shank": 4.33,
        "thigh": 14.16,
        "upper_arm": 2.71,
        "forearm": 1.62,
        "hand": 0.61,
        "head": 6.94,
        "trunk": 43.46,
    }
    for seg, pct in expected_pct.items():
        assert t.row(seg).mass_fraction * 100.0 == pytest.approx(pct, abs=1e-9), seg
    assert (t.reference_height_m, t.reference_mass_kg) == (1.741, 73.0)


def test_jensen_radii_follow_winter_and_de_leva_male():
    child, male = load_table("jensen_child"), load_table("deleva_male")
    for r in child.rows:
        # Winter gives one radius about the COM: the same for sagittal and transverse.
        assert r.r_sag_fraction == r.r_trans_fraction, r.name
        dl = {"head_neck": "head"}.get(r.name, r.name)
        assert r.r_long_fraction == male.row(dl).r_long_fraction, r.name
    assert child.row("trunk").r_sag_fraction == pytest.approx(0.503)
    assert child.row("head_neck").com_fraction == pytest.approx(1.0)
    assert child.row("thigh").length_m == pytest.approx(0.245)  # per m of stature
    assert child.reference_height_m == 1.0 and child.reference_mass_kg is None


def test_tables_cite_their_sources_and_are_cached():
    assert "de Leva" in load_table("deleva_female").source
    src = load_table("jensen_child").source
    assert "Jensen" in src and "Winter" in src
    assert load_table("deleva_male") is load_table("deleva_male")
    t = load_table("deleva_male")
    assert t.segment_names[:2] == ("head", "trunk") and len(t.segment_names) == 11
    with pytest.raises(dataclasses.FrozenInstanceError):
        t.rows[0].mass_fraction = 0.5  # type: ignore[misc]


def test_unknown_names_raise():
    with pytest.raises(ValueError, match="deleva_female"):
        load_table("dempster")
    with pytest.raises(KeyError, match="thigh"):
        load_table("deleva_male").row("femur")


# --- [human34] Table 2: de Leva female at 63 kg ---------------------------------------------

H34_HEIGHT_M, H34_MASS_KG = 1.70, 63.0

# [human34] Table 2 segment masses (kg) and the de Leva rows that make them up.
H34_MASSES = {
    "Skull": (4.208, ("head",)),
    "Torso": (26.819, ("trunk",)),
    "Thorax_Abdomen": (18.963, ("upper_trunk", "middle_trunk")),
    "Pelvis": (7.856, ("lower_trunk",)),
    "Thigh": (9.311, ("thigh",)),
    "Shank": (3.030, ("shank",)),
    "Foot": (0.813, ("foot",)),
    "Upper_Arm": (1.607, ("upper_arm",)),
    "Forearm": (0.869, ("forearm",)),
    "Hand": (0.353, ("hand",)),
}


@pytest.fixture(scope="module")
def female63() -> dict[str, ScaledSegment]:
    return scale_to_subject(load_table("deleva_female"), H34_HEIGHT_M, H34_MASS_KG)


@pytest.mark.parametrize("segment", list(H34_MASSES))
def test_human34_table2_segment_masses(female63, segment):
    printed, rows = H34_MASSES[segment]
    mass = sum(female63[r].mass_kg for r in rows)
    # Printed to 3 decimals: half a unit of the last digit (1e-9 for float representation;
    # Upper_Arm is 1.6065 exactly, printed 1.607).
    assert abs(mass - printed) <= 0.0005 + 1e-9


def test_human34_table2_whole_body_mass(female63):
    t = load_table("deleva_female")
    # [human34] prints 62.993 kg, the sum of its own rounded segment masses; the unrounded
    # total is 0.9999 x 63 = 62.9937 kg, 0.0007 kg away: within the rounding of 14 terms, not
    # within the 0.0005 kg of one printed value.
    printed = {"head": "Skull", "trunk": "Torso", "upper_arm": "Upper_Arm", "forearm": "Forearm"}
    printed |= {"hand": "Hand", "thigh": "Thigh", "shank": "Shank", "foot": "Foot"}
    partition = [r for r in t.rows if r.whole_body]
    paper_sum = sum(H34_MASSES[printed[r.name]][0] * r.count for r in partition)
    assert paper_sum == pytest.approx(62.993, abs=1e-9)
    total = total_mass_kg(female63, t)
    assert total == pytest.approx(0.9999 * H34_MASS_KG, abs=1e-9)
    assert abs(total - 62.993) <= sum(r.count for r in partition) * 0.0005


# [human34] Table 2: length L and radii of gyration r_s, r_t, r_l (m). Its lengths are the
# subject's own (not 1.70/1.735 x de Leva's), so the check is on the ratios r/L.
H34_RADII = {
    "thigh": (0.3616, 0.1334, 0.1316, 0.0586),
    "shank": (0.4337, 0.1175, 0.1158, 0.0403),
    "foot": (0.2524, 0.0755, 0.0704, 0.0351),
    "upper_arm": (0.2649, 0.0736, 0.0689, 0.0392),
    "forearm": (0.2556, 0.0667, 0.0657, 0.0240),
}


@pytest.mark.parametrize("segment", list(H34_RADII))
def test_human34_table2_radius_ratios_are_de_leva_female(segment):
    length, *radii = H34_RADII[segment]
    row = load_table("deleva_female").row(segment)
    ratios = (row.r_sag_fraction, row.r_trans_fraction, row.r_long_fraction)
    for ratio, printed in zip(ratios, radii, strict=True):
        assert abs(ratio * length - printed) <= 0.0006


def test_human34_table2_inertia_is_m_r_squared(female63):
    # Table 2 thigh: Ixx 0.1658 kg m^2 = 9.311 kg x (0.1334 m)^2 (= 0.16569).
    assert abs(9.311 * 0.1334**2 - 0.1658) <= 0.0002
    # The same law, on the table's own length and de Leva's ratio:
    row = load_table("deleva_female").row("thigh")
    assert abs(female63["thigh"].mass_kg * (row.r_sag_fraction * 0.3616) ** 2 - 0.1658) <= 0.0002
    for s in female63.values():
        assert s.inertia_sag_kgm2 == pytest.approx(s.mass_kg * s.r_sag_m**2, rel=1e-12)
        assert s.inertia_trans_kgm2 == pytest.approx(s.mass_kg * s.r_trans_m**2, rel=1e-12)
        assert s.inertia_long_kgm2 == pytest.approx(s.mass_kg * s.r_long_m**2, rel=1e-12)


# --- scaling laws -----------------------------------------------------------------------------


@pytest.mark.parametrize("name", TABLES)
def test_doubling_mass_doubles_masses_and_inertias(name):
    t = load_table(name)
    a, b = scale_to_subject(t, 1.2, 30.0), scale_to_subject(t, 1.2, 60.0)
    for seg in t.segment_names:
        assert b[seg].mass_kg == pytest.approx(2 * a[seg].mass_kg, rel=1e-12)
        assert b[seg].inertia_long_kgm2 == pytest.approx(2 * a[seg].inertia_long_kgm2, rel=1e-12)
        assert b[seg].inertia_sag_kgm2 == pytest.approx(2 * a[seg].inertia_sag_kgm2, rel=1e-12)
        assert b[seg].length_m == a[seg].length_m
    assert total_mass_kg(b, t) == pytest.approx(2 * total_mass_kg(a, t), rel=1e-12)


@pytest.mark.parametrize("name", TABLES)
def test_height_scales_lengths_linearly_and_inertias_quadratically(name):
    t, s = load_table(name), 1.3
    a, b = scale_to_subject(t, 1.4, 50.0), scale_to_subject(t, 1.4 * s, 50.0)
    for seg in t.segment_names:
        assert b[seg].length_m == pytest.approx(s * a[seg].length_m, rel=1e-12)
        assert b[seg].com_from_proximal_m == pytest.approx(s * a[seg].com_from_proximal_m)
        assert b[seg].r_trans_m == pytest.approx(s * a[seg].r_trans_m, rel=1e-12)
        assert b[seg].inertia_trans_kgm2 == pytest.approx(s**2 * a[seg].inertia_trans_kgm2)
        assert b[seg].mass_kg == a[seg].mass_kg


def test_reference_subject_gets_reference_lengths_and_fractions():
    t = load_table("deleva_male")
    s = scale_to_subject(t, t.reference_height_m, t.reference_mass_kg)
    thigh, row = s["thigh"], t.row("thigh")
    assert thigh.length_m == pytest.approx(0.4222)
    assert thigh.com_from_proximal_m == pytest.approx(0.4095 * 0.4222)
    assert thigh.mass_kg == pytest.approx(0.1416 * 73.0)
    assert thigh.r_long_m == pytest.approx(row.r_long_fraction * 0.4222)


@pytest.mark.parametrize(
    ("height", "mass", "arg"),
    [
        (0.5, 20.0, "height_m"),
        (2.6, 70.0, "height_m"),
        (170.0, 70.0, "height_m"),  # cm instead of m
        (-1.0, 70.0, "height_m"),
        (math.nan, 70.0, "height_m"),
        (True, 70.0, "height_m"),
        ("1.7", 70.0, "height_m"),
        (1.7, 5.0, "mass_kg"),
        (1.7, 251.0, "mass_kg"),
        (1.7, math.inf, "mass_kg"),
        (1.7, 0.0, "mass_kg"),
    ],
)
def test_bad_height_or_mass_raises(height, mass, arg):
    with pytest.raises(ValueError, match=rf"{arg}=.*expected a number in \("):
        scale_to_subject(load_table("deleva_female"), height, mass)


def test_range_edges_are_accepted():
    t = load_table("jensen_child")
    scale_to_subject(t, 2.5, 250.0)
    scale_to_subject(t, 0.51, 5.01)


def test_total_mass_requires_the_whole_partition(female63):
    t = load_table("deleva_female")
    partial = {k: v for k, v in female63.items() if k != "foot"}
    with pytest.raises(ValueError, match="foot"):
        total_mass_kg(partial, t)


# --- children -------------------------------------------------------------------------------


def test_jensen_child_shank_and_foot_weight():
    t = load_table("jensen_child")
    s = scale_to_subject(t, 1.15, 21.0)
    m = s["shank"].mass_kg + s["foot"].mass_kg
    assert m / 21.0 * 100.0 == pytest.approx(6.49, abs=0.005)
    # Independent hand number: (4.6 + 1.9) / 100.2 x 21 kg x 9.81 m/s^2 = 13.36 N.
    assert m * G == pytest.approx(13.36, abs=0.01)
    assert total_mass_kg(s, t) == pytest.approx(21.0, rel=1e-12)
    assert s["thigh"].length_m == pytest.approx(0.245 * 1.15)
