"""Shared PNG figures of run data (matplotlib, Agg backend: no display needed).

Every helper checks its inputs first (``ValueError`` on empty input or mismatched lengths),
then selects the Agg backend, draws, saves the PNG and closes the figure, so the helpers run in
worker processes and tests without a display and without leaking open figures.

Helpers:
    time_series_png: stacked panels against time, with units, reference lines and shaded spans.
    xy_path_png: paths in a plane (one or several views) with numbered reference points.
    phase_bars_png: one bar per phase (mean +- std of its samples) with paper-value markers.
    curve_with_paper_values_png: curves with the paper's tabulated values as markers.
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np

#: Resolution of every saved PNG (dots per inch).
DPI = 110


@dataclass(frozen=True)
class Panel:
    """One stacked panel of :func:`time_series_png`.

    Attributes:
        label: Quantity on the y axis, e.g. ``"hinge angle"``.
        unit: Its unit, e.g. ``"deg"``; the axis reads ``"label (unit)"`` (``label`` alone when
            empty).
        series: ``{legend: values}``, each 1-D, as long as the time axis and in ``unit``.
        reference: Horizontal reference lines ``{legend: value}`` in ``unit`` (a paper value, a
            set point), drawn dashed.
        shade: Shaded time spans ``(t0, t1, legend)`` in s (e.g. controller phases); spans that
            share a legend share a colour and one legend entry.
    """

    label: str
    unit: str
    series: Mapping[str, Any]
    reference: Mapping[str, float] = field(default_factory=dict)
    shade: Sequence[tuple[float, float, str]] = ()

    @property
    def ylabel(self) -> str:
        """The y-axis label, ``"label (unit)"``."""
        return f"{self.label} ({self.unit})" if self.unit else self.label


@dataclass(frozen=True)
class XYView:
    """One axes of :func:`xy_path_png` when a figure shows several planes side by side.

    Attributes:
        paths: ``{legend: points}``, each an ``(N, 2)`` array or an ``(x, y)`` tuple of equal-length
            1-D arrays, in the figure's unit.
        reference_points: ``{legend: points}`` drawn as markers numbered 1..M (e.g. a paper's
            target points), same forms as ``paths``.
        xlabel: Quantity on the x axis (the figure's unit is appended).
        ylabel: Quantity on the y axis (the figure's unit is appended).
        title: Title of this axes.
    """

    paths: Mapping[str, Any]
    reference_points: Mapping[str, Any] | None = None
    xlabel: str = "x"
    ylabel: str = "y"
    title: str = ""


def time_series_png(
    path: Path,
    time: np.ndarray,
    panels: Sequence[Panel | tuple[str, Mapping[str, np.ndarray]]],
    title: str = "",
) -> None:
    """Stacked panels against time, one per :class:`Panel` or ``(y label, {legend: series})``.

    Args:
        path: PNG file to write.
        time: Sample times in s, 1-D.
        panels: Top to bottom; a plain ``(y label, series)`` tuple is a panel whose y label
            already carries its unit.
        title: Figure title (none when empty).

    Raises:
        ValueError: No panels, a panel that is neither form, a series not as long as ``time``,
            or a shaded span that ends before it starts.
    """
    t = _vector("time", time)
    norm = [_as_panel(p) for p in panels]
    if not norm:
        raise ValueError("time_series_png needs at least one panel")
    for panel in norm:
        for name, y in panel.series.items():
            _vector(f"panel {panel.ylabel!r} series {name!r}", y, length=len(t))
        for t0, t1, name in panel.shade:
            if not t1 >= t0:
                raise ValueError(f"panel {panel.ylabel!r}: shade {name!r} ends before it starts")
    plt = _pyplot()
    height = max(3.0, 2.2 * len(norm))  # inches; a lone panel keeps room for title and legend
    fig, axes = plt.subplots(len(norm), 1, figsize=(8, height), sharex=True, squeeze=False)
    try:
        for ax, panel in zip(axes[:, 0], norm, strict=True):
            _draw_panel(ax, t, panel)
        axes[-1, 0].set_xlabel("time (s)")
        _save(fig, path, title)
    finally:
        plt.close(fig)


def xy_path_png(
    path: Path,
    paths: Mapping[str, Any] | Sequence[XYView],
    reference_points: Mapping[str, Any] | None = None,
    xlabel: str = "x",
    ylabel: str = "y",
    unit: str = "m",
    title: str = "",
    equal_aspect: bool = True,
    styles: Mapping[str, str] | None = None,
) -> None:
    """Paths in a plane (a tip path in mm, a COM path in m) with reference points marked.

    Args:
        path: PNG file to write.
        paths: ``{legend: points}`` for one axes, each an ``(N, 2)`` array or an ``(x, y)`` tuple
            of equal-length 1-D arrays in ``unit``; or a sequence of :class:`XYView` drawn side by
            side (each with its own paths, reference points and labels).
        reference_points: ``{legend: points}`` for one axes, drawn as markers numbered 1..M
            (e.g. a paper's target points); must be None when ``paths`` holds views.
        xlabel: Quantity on the x axis of one axes; ``"xlabel (unit)"`` is shown.
        ylabel: Quantity on the y axis of one axes; ``"ylabel (unit)"`` is shown.
        unit: Length unit of every coordinate, e.g. ``"mm"``.
        title: Figure title (none when empty).
        equal_aspect: Same scale on both axes (true shapes); off for long, flat paths.
        styles: Optional matplotlib format string per legend, e.g. ``{"reference": "k--"}``.

    Raises:
        ValueError: No paths, points that are not ``(N, 2)`` or have x and y of different
            lengths, or ``reference_points`` given alongside views.
    """
    if isinstance(paths, Mapping):
        views = [XYView(paths, reference_points, xlabel, ylabel)]
    else:
        views = list(paths)
        if reference_points is not None:
            raise ValueError("pass reference_points inside each XYView when paths holds views")
        if not all(isinstance(v, XYView) for v in views):
            raise ValueError("paths must be a mapping of points or a sequence of XYView")
    if not views:
        raise ValueError("xy_path_png needs at least one view")
    drawn = []
    for v in views:
        lines = {k: _points(f"path {k!r}", p) for k, p in v.paths.items()}
        marks = {k: _points(f"reference {k!r}", p) for k, p in (v.reference_points or {}).items()}
        if not lines and not marks:
            raise ValueError("xy_path_png needs at least one path or reference point per view")
        drawn.append((v, lines, marks))
    styles = styles or {}
    plt = _pyplot()
    n = len(drawn)
    fig, axes = plt.subplots(1, n, figsize=(5 * n if n > 1 else 8, 4.5), squeeze=False)
    try:
        for ax, (v, lines, marks) in zip(axes[0], drawn, strict=True):
            for k, p in lines.items():
                fmt = styles.get(k)
                args = (p[:, 0], p[:, 1], fmt) if fmt else (p[:, 0], p[:, 1])
                ax.plot(*args, lw=1.3, label=k)
            for k, p in marks.items():
                ax.plot(p[:, 0], p[:, 1], styles.get(k, "ro"), label=k)
                for i, q in enumerate(p, start=1):
                    ax.annotate(
                        str(i), tuple(q), textcoords="offset points", xytext=(4, 4), fontsize=8
                    )
            ax.set_xlabel(_with_unit(v.xlabel, unit))
            ax.set_ylabel(_with_unit(v.ylabel, unit))
            if v.title:
                ax.set_title(v.title)
            if equal_aspect:
                ax.axis("equal")
            ax.grid(alpha=0.3)
        axes[0, 0].legend(loc="best", fontsize=8)
        _save(fig, path, title)
    finally:
        plt.close(fig)


def phase_bars_png(
    path: Path,
    phases: Sequence[str],
    values: Sequence[Any],
    unit: str,
    title: str = "",
    paper_values: Sequence[float | None] | Mapping[str, float] | None = None,
    ylabel: str = "value",
) -> None:
    """One bar per phase (e.g. stance and flight durations) with optional paper markers.

    Args:
        path: PNG file to write.
        phases: Bar names, left to right.
        values: Per phase a number, or a 1-D array of samples (the bar is their mean and the
            error bar their standard deviation; no bar when empty), in ``unit``.
        unit: Unit of ``values``, e.g. ``"s"``.
        title: Figure title (none when empty).
        paper_values: The paper's value per bar, drawn as a black diamond: a sequence aligned
            with ``phases`` (None or NaN: no marker) or ``{phase: value}``.
        ylabel: Quantity on the y axis; ``"ylabel (unit)"`` is shown.

    Raises:
        ValueError: No phases, ``values`` or ``paper_values`` not one per phase, a paper value
            for an unknown phase, or samples that are not 1-D.
    """
    names = list(phases)
    if not names:
        raise ValueError("phase_bars_png needs at least one phase")
    if len(values) != len(names):
        raise ValueError(f"{len(values)} values for {len(names)} phases")
    samples = [
        np.atleast_1d(_vector(f"phase {p!r} values", v, ndim=(0, 1)))
        for p, v in zip(names, values, strict=True)
    ]
    mean = np.array([s.mean() if s.size else np.nan for s in samples])
    std = np.array([s.std() if s.size > 1 else 0.0 for s in samples])
    paper = _paper_per_phase(names, paper_values)
    plt = _pyplot()
    fig, ax = plt.subplots(figsize=(max(4.0, 1.3 * len(names) + 2.0), 3.6))
    try:
        x = np.arange(len(names))
        spread = std if np.any(std > 0) else None
        label = "simulation (mean +- std)" if spread is not None else "simulation"
        ax.bar(x, mean, yerr=spread, capsize=4, color="C0", alpha=0.8, label=label)
        if paper is not None and np.isfinite(paper).any():
            ok = np.isfinite(paper)
            ax.plot(x[ok], paper[ok], "kD", ms=7, label="paper")
            ax.legend(loc="best", fontsize=8)
        ax.set_xticks(x, names, rotation=20 if max(len(n) for n in names) > 10 else 0)
        ax.set_ylabel(_with_unit(ylabel, unit))
        ax.grid(alpha=0.3, axis="y")
        _save(fig, path, title)
    finally:
        plt.close(fig)


def curve_with_paper_values_png(
    path: Path,
    x: np.ndarray,
    y: np.ndarray | Mapping[str, np.ndarray],
    paper_points: Any,
    xlabel: str,
    ylabel: str,
    title: str = "",
) -> None:
    """Curves with the paper's values as markers on them (e.g. a gait table at its phase times).

    Args:
        path: PNG file to write.
        x: Abscissa, 1-D, e.g. time or gait phase in s; ``xlabel`` names it with its unit.
        y: One curve (1-D, as long as ``x``) or ``{legend: curve}``, in the unit of ``ylabel``.
        paper_points: The paper's values: an ``(M, 2)`` array or ``(xs, ys)`` tuple, or, for
            several curves, ``{legend: points}``; points whose legend is also a curve's take that
            curve's colour.
        xlabel: x-axis label with unit, e.g. ``"phase (s)"``.
        ylabel: y-axis label with unit, e.g. ``"tip x (mm)"``.
        title: Figure title (none when empty).

    Raises:
        ValueError: ``x`` not 1-D, a curve not as long as ``x``, no curves, or paper points that
            are not ``(M, 2)`` or have xs and ys of different lengths.
    """
    xs = _vector("x", x)
    curves = dict(y) if isinstance(y, Mapping) else {"simulation": y}
    if not curves:
        raise ValueError("curve_with_paper_values_png needs at least one curve")
    curves = {k: _vector(f"curve {k!r}", v, length=len(xs)) for k, v in curves.items()}
    if isinstance(paper_points, Mapping):
        marks = {k: _points(f"paper {k!r}", p) for k, p in paper_points.items()}
    else:
        marks = {"paper": _points("paper", paper_points)}
    plt = _pyplot()
    fig, ax = plt.subplots(figsize=(8, 4))
    try:
        colors = {}
        for i, (k, v) in enumerate(curves.items()):
            colors[k] = f"C{i % 10}"
            ax.plot(xs, v, color=colors[k], lw=1.3, label=k)
        for k, p in marks.items():
            color = colors.get(k, "k")
            lab = f"{k} (paper)" if k in colors else k
            ax.plot(p[:, 0], p[:, 1], "D", color=color, mec="k", ms=6, ls="none", label=lab)
        ax.set_xlabel(xlabel)
        ax.set_ylabel(ylabel)
        ax.grid(alpha=0.3)
        ax.legend(loc="best", fontsize=8)
        _save(fig, path, title)
    finally:
        plt.close(fig)


# --- internals ---------------------------------------------------------------------------

#: Colours of shaded spans (light, so the curves stay readable on top).
_SHADE_CMAP = "Pastel1"


def _pyplot() -> Any:
    """``matplotlib.pyplot`` on the Agg backend (imported lazily: plotting is optional)."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    return plt


def _save(fig: Any, path: Path, title: str) -> None:
    if title:
        fig.suptitle(title)
    fig.tight_layout()
    fig.savefig(Path(path), dpi=DPI)


def _with_unit(label: str, unit: str) -> str:
    return f"{label} ({unit})" if unit else label


def _as_panel(panel: Any) -> Panel:
    if isinstance(panel, Panel):
        return panel
    if isinstance(panel, tuple) and len(panel) == 2 and isinstance(panel[1], Mapping):
        return Panel(label=str(panel[0]), unit="", series=panel[1])
    raise ValueError(f"a panel is a Panel or a (y label, {{legend: series}}) tuple, got {panel!r}")


def _vector(
    what: str, value: Any, length: int | None = None, ndim: tuple[int, ...] = (1,)
) -> np.ndarray:
    a = np.asarray(value, dtype=float)
    if a.ndim not in ndim:
        raise ValueError(f"{what} must be {' or '.join(f'{d}-D' for d in ndim)}, got {a.shape}")
    if length is not None and len(a) != length:
        raise ValueError(f"{what} has {len(a)} samples, expected {length}")
    return a


def _points(what: str, value: Any) -> np.ndarray:
    """``(N, 2)`` points from an ``(N, 2)`` array or an ``(x, y)`` tuple of 1-D arrays."""
    if isinstance(value, tuple) and len(value) == 2:
        px = _vector(f"{what} x", value[0])
        py = _vector(f"{what} y", value[1], length=len(px))
        return np.column_stack([px, py])
    a = np.asarray(value, dtype=float)
    if a.ndim != 2 or a.shape[1] != 2:
        raise ValueError(f"{what} must be (N, 2) points or an (x, y) tuple, got {a.shape}")
    return a


def _paper_per_phase(names: list[str], paper: Any) -> np.ndarray | None:
    if paper is None:
        return None
    if isinstance(paper, Mapping):
        unknown = set(paper) - set(names)
        if unknown:
            raise ValueError(f"paper values for unknown phases {sorted(unknown)}")
        return np.array([float(paper.get(n, np.nan)) for n in names])
    if len(paper) != len(names):
        raise ValueError(f"{len(paper)} paper values for {len(names)} phases")
    return np.array([np.nan if v is None else float(v) for v in paper])


def _draw_panel(ax: Any, t: np.ndarray, panel: Panel) -> None:
    import matplotlib

    cmap = matplotlib.colormaps[_SHADE_CMAP]
    shade_colors: dict[str, Any] = {}
    for t0, t1, name in panel.shade:
        first = name not in shade_colors
        if first:
            shade_colors[name] = cmap(len(shade_colors) % cmap.N)
        ax.axvspan(
            t0,
            t1,
            color=shade_colors[name],
            alpha=0.7,
            lw=0,
            zorder=0,
            label=name if first else None,
        )
    for name, y in panel.series.items():
        ax.plot(t, np.asarray(y, dtype=float), label=name, lw=1.2)
    for k, (name, value) in enumerate(panel.reference.items(), start=len(panel.series)):
        ax.axhline(float(value), color=f"C{k % 10}", ls="--", lw=1.0, label=name)
    ax.set_ylabel(panel.ylabel)
    ax.grid(alpha=0.3)
    entries = len(panel.series) + len(panel.reference) + len(shade_colors)
    if entries > 1:
        ax.legend(loc="best", fontsize=8, ncol=2 if entries > 4 else 1)
