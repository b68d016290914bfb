"""Paper targets: a system's checkable claims, evaluated on every run that they apply to.

A :class:`PaperCheck` says what the paper claims (value, source table/equation), how the same
quantity is measured on a run, the tolerance, and whether it is a *gate* (asserted by tests;
a failing gate fails the run's check table) or a *report* (shown honestly, never tuned).
"""

from __future__ import annotations

import dataclasses
import math
from collections.abc import Callable, Mapping, Sequence
from typing import Any, Literal

from biosim.core.record import RunData


def _always(cfg: Any) -> bool:
    return True


@dataclasses.dataclass(frozen=True)
class PaperCheck:
    """One claim of a paper.

    Attributes:
        name: short snake_case id (``compound_pendulum_period``).
        source: where the claim is (``[exo12] Eq. 21``; keys in docs/papers.md), or
            ``(derived)`` / ``(choice)`` for our own targets.
        description: what is compared, in words.
        paper_value: the paper's (or the paper's equation's) number. May depend on the
            run's parameters: pass ``expected`` instead.
        unit: unit of both values.
        tolerance: allowed deviation, relative (fraction) or absolute per ``tolerance_kind``.
        measure: ``measure(run) -> float`` on the simulated run, for a quantity that is not
            one of the system's metrics.
        metric: instead of ``measure``, the key (dotted for nested ones: ``elements.coxa.l``)
            of a scalar in the system's computed metrics (``metrics.json`` ``results``): the
            check reads the number the run already computed instead of computing it again.
        kind: ``gate`` or ``report``.
        comparison: ``within`` (|sim - paper| <= tol), ``at_least`` (sim >= paper - tol) or
            ``at_most`` (sim <= paper + tol).
        applies: ``applies(config) -> bool``; a check is evaluated only where it makes sense.
        expected: optional ``expected(run) -> float`` for claims that are equations evaluated
            at the run's parameters; overrides ``paper_value``.
    """

    name: str
    source: str
    description: str
    unit: str
    tolerance: float
    measure: Callable[[RunData], float] | None = None
    metric: str | None = None
    paper_value: float = math.nan
    kind: Literal["gate", "report"] = "gate"
    tolerance_kind: Literal["rel", "abs"] = "rel"
    comparison: Literal["within", "at_least", "at_most"] = "within"
    applies: Callable[[Any], bool] = _always
    expected: Callable[[RunData], float] | None = None

    def __post_init__(self) -> None:
        if (self.measure is None) == (self.metric is None):
            raise ValueError(f"PaperCheck {self.name!r}: give exactly one of measure or metric")

    def evaluate(self, run: RunData, results: Mapping[str, Any] | None = None) -> dict[str, Any]:
        """Measure and compare; never raises for a failed measurement (reports it).

        Args:
            run: the recorded run.
            results: the system's computed metrics for ``run`` (read by ``metric`` checks).
        """
        try:
            ref = float(self.expected(run)) if self.expected else float(self.paper_value)
            if self.metric is not None:
                sim = float(_lookup(results, self.metric))
            else:
                sim = float(self.measure(run))
        except Exception as exc:  # noqa: BLE001 - a broken measurement is reported, not fatal
            return self._row(math.nan, math.nan, False, f"not measurable: {exc}")
        tol_abs = self.tolerance * abs(ref) if self.tolerance_kind == "rel" else self.tolerance
        if not (math.isfinite(sim) and math.isfinite(ref)):
            passed = False
        elif self.comparison == "within":
            passed = abs(sim - ref) <= tol_abs
        elif self.comparison == "at_least":
            passed = sim >= ref - tol_abs
        else:
            passed = sim <= ref + tol_abs
        return self._row(ref, sim, passed, "")

    def _row(self, ref: float, sim: float, passed: bool, note: str) -> dict[str, Any]:
        err = (sim - ref) / ref if ref != 0.0 and math.isfinite(ref) else math.nan
        return {
            "name": self.name,
            "source": self.source,
            "description": self.description,
            "kind": self.kind,
            "comparison": self.comparison,
            "paper_value": ref,
            "simulated_value": sim,
            "unit": self.unit,
            "relative_error": err,
            "tolerance": self.tolerance,
            "tolerance_kind": self.tolerance_kind,
            "passed": bool(passed),
            "note": note,
        }


def _lookup(results: Mapping[str, Any] | None, key: str) -> Any:
    """``results[a][b]`` for the dotted key ``a.b``; a missing key is "not computed"."""
    node: Any = results
    for part in key.split("."):
        if not isinstance(node, Mapping) or part not in node:
            raise KeyError(f"metric {key!r} was not computed")
        node = node[part]
    return node


def evaluate_checks(
    checks: Sequence[PaperCheck], run: RunData, results: Mapping[str, Any] | None = None
) -> list[dict[str, Any]]:
    """Evaluate the checks that apply to ``run.config``.

    Args:
        checks: the system's paper checks.
        run: the recorded run.
        results: the system's metrics already computed for ``run``.
    """
    return [c.evaluate(run, results) for c in checks if c.applies(run.config)]


def format_table(rows: Sequence[dict[str, Any]]) -> str:
    """The check rows as a fixed-width text table."""
    if not rows:
        return "paper checks: none apply to this configuration"
    head = ("check", "source", "kind", "paper", "simulated", "unit", "tol", "result")
    body = []
    for r in rows:
        tol = (
            f"{100 * r['tolerance']:.3g}%"
            if r["tolerance_kind"] == "rel"
            else f"{r['tolerance']:.3g}"
        )
        sym = {"within": "±", "at_least": "≥-", "at_most": "≤+"}[r["comparison"]]
        verdict = "pass" if r["passed"] else ("FAIL" if r["kind"] == "gate" else "off")
        body.append(
            (
                r["name"],
                r["source"],
                r["kind"],
                f"{r['paper_value']:.6g}",
                f"{r['simulated_value']:.6g}",
                r["unit"],
                sym + tol,
                verdict + (f" ({r['note']})" if r["note"] else ""),
            )
        )
    widths = [max(len(str(x)) for x in col) for col in zip(head, *body, strict=False)]
    lines = [
        "  ".join(str(x).ljust(w) for x, w in zip(row, widths, strict=False))
        for row in (head, *body)
    ]
    lines.insert(1, "  ".join("-" * w for w in widths))
    return "\n".join(lines)
