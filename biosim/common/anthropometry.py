"""Anthropometric tables: segment masses, lengths, COM positions and inertias of a human body.

Three tables ship as CSV files in ``biosim/common/data/`` (each begins with ``#`` comment lines
that cite its sources; ``#@ key: value`` lines carry the reference subject):

* ``deleva_female``, ``deleva_male``: de Leva P. (1996) "Adjustments to Zatsiorsky-Seluyanov's
  segment inertia parameters", J. Biomech. 29(9):1223-1230, Table 4. Reference subjects:
  female stature 1.735 m, mass 61.9 kg; male stature 1.741 m, mass 73.0 kg. The whole-body
  partition is head, trunk and two each of upper_arm, forearm, hand, thigh, shank, foot; it
  sums to 100.00 % (male) and 99.99 % (female, de Leva's printed rounding, kept as printed).
  ``upper_trunk``, ``middle_trunk``, ``lower_trunk`` split the trunk row a second way (their
  masses and lengths sum to it) and are not part of the partition.
* ``jensen_child`` (ages 4-7): mass fractions of the 6-year-old boys of Jensen R.K. (1989)
  "Changes in segment inertia proportions between 4 and 20 years", J. Biomech.
  22(6-7):529-536 (head_neck, trunk and limbs; those proportions change slowly over 4-7
  years). As published they sum to 100.2 %; :func:`load_table` rescales them to exactly
  100 %. Jensen gives no COM or gyration ratios usable here, so COM positions and the radius of
  gyration about the COM come from Winter D.A. (2009) "Biomechanics and Motor Control of Human
  Movement", 4th ed., Table 4.1. Winter gives one radius per segment; it is used for the
  sagittal and transverse axes. The trunk radius, 50.3 %, is Winter's trunk-head-neck value
  (he gives none for the trunk alone). The longitudinal radius is de Leva's male ratio of the
  same segment (head_neck takes de Leva's head, trunk takes de Leva's trunk). Segment lengths
  are Winter's Fig. 4.1 fractions of stature (Drillis & Contini): these are *adult*
  proportions, so a system that has measured segment lengths should use those instead.

Scaling rule (:func:`scale_to_subject`), for a subject of stature ``H`` and mass ``M``:

* segment mass = mass fraction x ``M``;
* segment length = reference length x ``H`` / reference stature (geometric similarity);
* COM position and radii of gyration = the table's fractions of the scaled length;
* principal moments of inertia about the COM: ``I = m (r L)^2`` per axis.

Units: SI (m, kg, kg m^2) everywhere except the CSV files, which keep the published units
(mm, % of body mass, % of segment length).
"""

from __future__ import annotations

import csv
import dataclasses
import functools
import io
import math
import numbers
from collections.abc import Mapping
from importlib import resources

# Table name -> CSV file in biosim/common/data/.
_TABLE_FILES: dict[str, str] = {
    "deleva_female": "deleva1996_female.csv",
    "deleva_male": "deleva1996_male.csv",
    "jensen_child": "jensen1989_child.csv",
}

_COLUMNS = (
    "segment",
    "proximal",
    "distal",
    "length_mm",
    "mass_pct",
    "com_pct",
    "r_sag_pct",
    "r_trans_pct",
    "r_long_pct",
    "count",
    "whole_body",
)

# Accepted subject sizes, (low, high]: wide enough for children of 4-7 years (about 1.0-1.3 m,
# 15-40 kg) and large adults, narrow enough to catch unit mistakes (cm for m, g or lb for kg).
HEIGHT_RANGE_M = (0.5, 2.5)
MASS_RANGE_KG = (5.0, 250.0)


@dataclasses.dataclass(frozen=True)
class SegmentRow:
    """One segment of a table, as fractions (not percent).

    Attributes:
        name: segment name (``thigh``).
        proximal: landmark code of the first endpoint; the COM is measured from it.
        distal: landmark code of the second endpoint.
        length_m: segment length of the table's reference subject (m).
        mass_fraction: segment mass / body mass, one side for bilateral segments.
        com_fraction: COM distance from ``proximal`` / segment length.
        r_sag_fraction: radius of gyration about the COM, sagittal axis / segment length.
        r_trans_fraction: radius of gyration about the COM, transverse axis / segment length.
        r_long_fraction: radius of gyration about the COM, longitudinal axis / segment length.
        count: 1 for axial segments, 2 for bilateral ones (left + right).
        whole_body: whether the row belongs to the whole-body partition (``False`` for rows
            that split another row a second way, such as de Leva's trunk sub-rows).
    """

    name: str
    proximal: str
    distal: str
    length_m: float
    mass_fraction: float
    com_fraction: float
    r_sag_fraction: float
    r_trans_fraction: float
    r_long_fraction: float
    count: int
    whole_body: bool


@dataclasses.dataclass(frozen=True)
class AnthropometricTable:
    """A table of segment parameters and the reference subject it was measured on.

    Attributes:
        name: table name as passed to :func:`load_table` (``deleva_female``).
        source: citation of the table's data.
        reference_height_m: stature of the reference subject (m); segment lengths scale with
            the ratio of the subject's stature to it.
        reference_mass_kg: body mass of the reference subject (kg), or ``None`` where the
            table has no single reference subject (``jensen_child``). Informational only:
            scaling uses mass fractions, which do not depend on it.
        rows: the segments, in file order.
    """

    name: str
    source: str
    reference_height_m: float
    reference_mass_kg: float | None
    rows: tuple[SegmentRow, ...]

    def row(self, name: str) -> SegmentRow:
        """The row of one segment.

        Args:
            name: segment name (``thigh``).

        Returns:
            That segment's row.

        Raises:
            KeyError: no segment of that name; the message lists the table's segments.
        """
        for r in self.rows:
            if r.name == name:
                return r
        names = ", ".join(self.segment_names)
        raise KeyError(f"table {self.name!r} has no segment {name!r}; segments: {names}")

    @property
    def segment_names(self) -> tuple[str, ...]:
        """Names of all rows, in file order (whole-body partition and alternative splits)."""
        return tuple(r.name for r in self.rows)


@dataclasses.dataclass(frozen=True)
class ScaledSegment:
    """One segment scaled to a subject (SI units).

    Attributes:
        name: segment name.
        mass_kg: segment mass (kg), one side for bilateral segments.
        length_m: segment length (m).
        com_from_proximal_m: COM distance from the proximal endpoint, along the segment (m).
        r_sag_m: radius of gyration about the COM, sagittal axis (m).
        r_trans_m: radius of gyration about the COM, transverse axis (m).
        r_long_m: radius of gyration about the COM, longitudinal axis (m).
        inertia_sag_kgm2: principal moment of inertia about the COM, sagittal axis (kg m^2).
        inertia_trans_kgm2: principal moment of inertia about the COM, transverse axis (kg m^2).
        inertia_long_kgm2: principal moment of inertia about the COM, longitudinal axis
            (kg m^2).
    """

    name: str
    mass_kg: float
    length_m: float
    com_from_proximal_m: float
    r_sag_m: float
    r_trans_m: float
    r_long_m: float
    inertia_sag_kgm2: float
    inertia_trans_kgm2: float
    inertia_long_kgm2: float


def _parse_table(name: str, text: str) -> AnthropometricTable:
    """Parse one CSV file's text (``#`` comments, ``#@ key: value`` metadata, then data)."""
    meta: dict[str, str] = {}
    data_lines: list[str] = []
    for line in text.splitlines():
        if line.startswith("#@"):
            key, sep, value = line[2:].partition(":")
            if not sep:
                raise ValueError(f"{name}: metadata line without ':': {line!r}")
            meta[key.strip()] = value.strip()
        elif line.startswith("#") or not line.strip():
            continue
        else:
            data_lines.append(line)
    for key in ("source", "reference_height_m", "reference_mass_kg", "rescale_mass"):
        if key not in meta:
            raise ValueError(f"{name}: missing metadata line '#@ {key}: ...'")

    reader = csv.DictReader(io.StringIO("\n".join(data_lines)))
    if tuple(reader.fieldnames or ()) != _COLUMNS:
        raise ValueError(f"{name}: columns {reader.fieldnames} != expected {list(_COLUMNS)}")

    ref_height = float(meta["reference_height_m"])
    ref_mass = (
        None if meta["reference_mass_kg"].lower() == "none" else float(meta["reference_mass_kg"])
    )
    rows = []
    for rec in reader:
        row = SegmentRow(
            name=rec["segment"],
            proximal=rec["proximal"],
            distal=rec["distal"],
            length_m=float(rec["length_mm"]) / 1000.0,
            mass_fraction=float(rec["mass_pct"]) / 100.0,
            com_fraction=float(rec["com_pct"]) / 100.0,
            r_sag_fraction=float(rec["r_sag_pct"]) / 100.0,
            r_trans_fraction=float(rec["r_trans_pct"]) / 100.0,
            r_long_fraction=float(rec["r_long_pct"]) / 100.0,
            count=int(rec["count"]),
            whole_body=rec["whole_body"] == "1",
        )
        # Catch typos in the data files at load time rather than as odd inertias later.
        if not (
            row.length_m > 0
            and 0 < row.mass_fraction < 1
            and 0 <= row.com_fraction <= 1
            and all(
                0 < f < 1 for f in (row.r_sag_fraction, row.r_trans_fraction, row.r_long_fraction)
            )
            and row.count in (1, 2)
            and rec["whole_body"] in ("0", "1")
        ):
            raise ValueError(f"{name}: implausible row {rec}")
        rows.append(row)
    names = [r.name for r in rows]
    if len(set(names)) != len(names):
        raise ValueError(f"{name}: duplicate segment names in {names}")

    rescale = meta["rescale_mass"].lower()
    if rescale not in ("yes", "no"):
        raise ValueError(f"{name}: rescale_mass must be 'yes' or 'no', got {rescale!r}")
    if rescale == "yes":
        # The published fractions do not sum to 100 % (Jensen: 100.2 %); divide every row,
        # partition or not, by the partition's sum so the whole body is exactly the body mass.
        total = sum(r.mass_fraction * r.count for r in rows if r.whole_body)
        rows = [dataclasses.replace(r, mass_fraction=r.mass_fraction / total) for r in rows]

    return AnthropometricTable(
        name=name,
        source=meta["source"],
        reference_height_m=ref_height,
        reference_mass_kg=ref_mass,
        rows=tuple(rows),
    )


@functools.cache
def load_table(name: str) -> AnthropometricTable:
    """Load one of the packaged anthropometric tables (cached; tables are immutable).

    Args:
        name: ``deleva_female``, ``deleva_male`` or ``jensen_child``.

    Returns:
        The table, with fractions (not percent) and lengths in m. ``jensen_child`` masses are
        rescaled so that the whole-body partition sums to exactly 1; de Leva's are as printed.

    Raises:
        ValueError: unknown table name, or a malformed data file.
    """
    if name not in _TABLE_FILES:
        raise ValueError(
            f"unknown anthropometric table {name!r}; expected one of {list(_TABLE_FILES)}"
        )
    text = (
        resources.files("biosim.common")
        .joinpath("data", _TABLE_FILES[name])
        .read_text(encoding="utf-8")
    )
    return _parse_table(name, text)


def _check_range(arg: str, value: object, bounds: tuple[float, float], unit: str) -> float:
    """Return ``value`` as float if it is a real number in ``(low, high]``, else raise."""
    low, high = bounds
    # bool is an int subclass: True would pass as 1 m or silently fail as 1 kg.
    ok = isinstance(value, numbers.Real) and not isinstance(value, bool)
    if ok:
        value = float(value)
        ok = math.isfinite(value) and low < value <= high
    if not ok:
        raise ValueError(f"{arg}={value!r}: expected a number in ({low:g}, {high:g}] {unit}")
    return value


def scale_to_subject(
    table: AnthropometricTable, height_m: float, mass_kg: float
) -> dict[str, ScaledSegment]:
    """Scale every row of a table to a subject of given stature and body mass.

    Scaling rule: segment mass = mass fraction x ``mass_kg``; segment length = the reference
    subject's length x ``height_m`` / ``table.reference_height_m`` (geometric similarity); COM
    position and radii of gyration are the table's fractions of the scaled length; each
    principal moment of inertia about the COM is ``I = m (r L)^2``.

    Args:
        table: a table from :func:`load_table`.
        height_m: the subject's stature (m), in (0.5, 2.5].
        mass_kg: the subject's body mass (kg), in (5, 250].

    Returns:
        Segment name -> :class:`ScaledSegment`, for every row of the table (the trunk sub-rows
        included; bilateral segments appear once and describe one side).

    Raises:
        ValueError: ``height_m`` or ``mass_kg`` is not a finite number in its range; the
            message names the argument, its value and the range.
    """
    height_m = _check_range("height_m", height_m, HEIGHT_RANGE_M, "m")
    mass_kg = _check_range("mass_kg", mass_kg, MASS_RANGE_KG, "kg")
    length_scale = height_m / table.reference_height_m
    out: dict[str, ScaledSegment] = {}
    for r in table.rows:
        m = r.mass_fraction * mass_kg
        length = r.length_m * length_scale
        r_sag, r_trans, r_long = (
            f * length for f in (r.r_sag_fraction, r.r_trans_fraction, r.r_long_fraction)
        )
        out[r.name] = ScaledSegment(
            name=r.name,
            mass_kg=m,
            length_m=length,
            com_from_proximal_m=r.com_fraction * length,
            r_sag_m=r_sag,
            r_trans_m=r_trans,
            r_long_m=r_long,
            inertia_sag_kgm2=m * r_sag**2,
            inertia_trans_kgm2=m * r_trans**2,
            inertia_long_kgm2=m * r_long**2,
        )
    return out


def total_mass_kg(scaled: Mapping[str, ScaledSegment], table: AnthropometricTable) -> float:
    """Whole-body mass of a scaled table: the partition's segments, bilateral ones twice.

    Args:
        scaled: output of :func:`scale_to_subject` for ``table``.
        table: the table that was scaled (it says which rows form the partition and how many
            of each there are).

    Returns:
        Sum over the whole-body rows of ``count x mass_kg`` (kg). Equals the subject's mass
        times the partition's fraction sum (1 for ``jensen_child``; 0.9999 for
        ``deleva_female``).

    Raises:
        ValueError: ``scaled`` lacks a segment of the partition.
    """
    missing = [r.name for r in table.rows if r.whole_body and r.name not in scaled]
    if missing:
        raise ValueError(f"scaled segments lack {missing} of table {table.name!r}")
    return sum(scaled[r.name].mass_kg * r.count for r in table.rows if r.whole_body)
