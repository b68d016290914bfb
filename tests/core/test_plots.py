"""The shared figure helpers write valid PNGs and reject mismatched inputs."""

from __future__ import annotations

from pathlib import Path

import matplotlib.image
import numpy as np
import pytest

from biosim.core.plots import (
    Panel,
    XYView,
    curve_with_paper_values_png,
    phase_bars_png,
    time_series_png,
    xy_path_png,
)

PNG_SIGNATURE = b"\x89PNG\r\n\x1a\n"
T = np.linspace(0.0, 2.0, 201)


def _assert_png(path: Path, min_px: int = 100) -> None:
    data = path.read_bytes()
    assert data[:8] == PNG_SIGNATURE
    img = matplotlib.image.imread(path)
    assert img.ndim == 3 and img.shape[2] in (3, 4)
    assert img.shape[0] >= min_px and img.shape[1] >= min_px
    assert float(img[..., :3].std()) > 0  # something was drawn


def test_time_series_tuple_panels(tmp_path: Path) -> None:
    out = tmp_path / "ts.png"
    time_series_png(out, T, [("angle (deg)", {"a": np.sin(T), "b": np.cos(T)})], title="t")
    _assert_png(out)


def test_time_series_panel_units_reference_shade(tmp_path: Path) -> None:
    out = tmp_path / "ts_panel.png"
    panels = [
        Panel(
            "height",
            "m",
            {"h": 0.6 + 0.05 * np.sin(T)},
            reference={"paper": 0.65},
            shade=[(0.0, 0.5, "stance"), (1.0, 1.5, "stance"), (0.5, 1.0, "flight")],
        ),
        ("plain (s)", {"x": T}),
    ]
    time_series_png(out, T, panels)
    _assert_png(out)
    assert panels[0].ylabel == "height (m)"
    assert Panel("phase", "", {}).ylabel == "phase"


def test_time_series_figure_size_grows_with_panels(tmp_path: Path) -> None:
    one, three = tmp_path / "one.png", tmp_path / "three.png"
    time_series_png(one, T, [Panel("x", "m", {"x": T})])
    time_series_png(three, T, [Panel("x", "m", {"x": T})] * 3)
    h1 = matplotlib.image.imread(one).shape[0]
    h3 = matplotlib.image.imread(three).shape[0]
    assert h3 > 2 * h1


@pytest.mark.parametrize(
    "panels",
    [
        [Panel("x", "m", {"x": T[:-1]})],
        [("x (m)", {"x": np.ones(3)})],
        [Panel("x", "m", {"x": T}, shade=[(1.0, 0.5, "backwards")])],
        [("x (m)",)],
        [],
    ],
)
def test_time_series_bad_inputs(tmp_path: Path, panels: list) -> None:
    with pytest.raises(ValueError):
        time_series_png(tmp_path / "bad.png", T, panels)
    assert not (tmp_path / "bad.png").exists()


def test_xy_path_single_view(tmp_path: Path) -> None:
    out = tmp_path / "xy.png"
    theta = np.linspace(0, 2 * np.pi, 100)
    xy_path_png(
        out,
        {"tip": np.column_stack([np.cos(theta), np.sin(theta)]), "com": (theta, 0.1 * theta)},
        reference_points={"paper targets": np.array([[1.0, 0.0], [0.0, 1.0], [-1.0, 0.0]])},
        xlabel="x",
        ylabel="y",
        unit="mm",
        title="path",
        styles={"tip": "k--"},
    )
    _assert_png(out)


def test_xy_path_views_side_by_side(tmp_path: Path) -> None:
    single, double = tmp_path / "single.png", tmp_path / "double.png"
    pts = np.array([[0.0, 0.0], [1.0, 2.0], [2.0, 1.0]])
    view = XYView(paths={"p": pts}, reference_points={"r": pts}, xlabel="x", ylabel="y")
    xy_path_png(single, [view], unit="mm", equal_aspect=False)
    xy_path_png(double, [view, XYView(paths={"p": pts[:, ::-1]}, title="side")], unit="mm")
    _assert_png(single)
    _assert_png(double)
    assert matplotlib.image.imread(double).shape[1] > matplotlib.image.imread(single).shape[1]


@pytest.mark.parametrize(
    ("paths", "refs"),
    [
        ({"p": (np.zeros(5), np.zeros(4))}, None),  # x and y of different lengths
        ({"p": np.zeros((5, 3))}, None),  # not (N, 2)
        ({"p": np.zeros((5, 2))}, {"r": (np.zeros(2), np.zeros(3))}),
        ({}, None),
        ([XYView(paths={"p": np.zeros((3, 2))})], {"r": np.zeros((1, 2))}),
        ([], None),
    ],
)
def test_xy_path_bad_inputs(tmp_path: Path, paths: object, refs: object) -> None:
    with pytest.raises(ValueError):
        xy_path_png(tmp_path / "bad.png", paths, refs)
    assert not (tmp_path / "bad.png").exists()


def test_phase_bars_scalars_and_samples(tmp_path: Path) -> None:
    scalars, samples = tmp_path / "bars.png", tmp_path / "bars_samples.png"
    phases = ["back stance", "flight", "front stance", "flight 2"]
    phase_bars_png(scalars, phases, [0.2, 0.1, 0.25, 0.08], "s", title="d")
    phase_bars_png(
        samples,
        phases,
        [np.array([0.2, 0.22]), [0.1], [], 0.08],
        "s",
        paper_values=[0.21, None, 0.25, float("nan")],
        ylabel="duration",
    )
    phase_bars_png(
        tmp_path / "bars_map.png", phases[:2], [1.0, 2.0], "s", paper_values={"flight": 2}
    )
    for out in (scalars, samples, tmp_path / "bars_map.png"):
        _assert_png(out)


@pytest.mark.parametrize(
    ("phases", "values", "paper"),
    [
        (["a", "b"], [1.0], None),
        (["a", "b"], [1.0, 2.0], [1.0]),
        (["a", "b"], [1.0, 2.0], {"c": 1.0}),
        (["a"], [np.zeros((2, 2))], None),
        ([], [], None),
    ],
)
def test_phase_bars_bad_inputs(tmp_path: Path, phases: list, values: list, paper: object) -> None:
    with pytest.raises(ValueError):
        phase_bars_png(tmp_path / "bad.png", phases, values, "s", paper_values=paper)
    assert not (tmp_path / "bad.png").exists()


def test_curve_with_paper_values(tmp_path: Path) -> None:
    one, many = tmp_path / "curve.png", tmp_path / "curves.png"
    tk = np.linspace(0.0, 2.0, 9)
    curve_with_paper_values_png(
        one, T, np.sin(T), np.column_stack([tk, np.sin(tk)]), "phase (s)", "x (mm)", title="c"
    )
    curve_with_paper_values_png(
        many,
        T,
        {"x": np.sin(T), "y": np.cos(T)},
        {"x": (tk, np.sin(tk)), "y": (tk, np.cos(tk)), "extra": np.array([[1.0, 0.0]])},
        "phase (s)",
        "tip (mm)",
    )
    _assert_png(one)
    _assert_png(many)


@pytest.mark.parametrize(
    ("y", "paper"),
    [
        (np.sin(T[:-5]), np.zeros((2, 2))),  # curve shorter than x
        ({"a": np.sin(T), "b": np.ones(4)}, np.zeros((2, 2))),
        (np.sin(T), (np.zeros(3), np.zeros(2))),  # paper xs and ys of different lengths
        (np.sin(T), np.zeros((3, 3))),
        ({}, np.zeros((2, 2))),
    ],
)
def test_curve_with_paper_values_bad_inputs(tmp_path: Path, y: object, paper: object) -> None:
    with pytest.raises(ValueError):
        curve_with_paper_values_png(tmp_path / "bad.png", T, y, paper, "x", "y")
    assert not (tmp_path / "bad.png").exists()


def test_helpers_close_their_figures(tmp_path: Path) -> None:
    import matplotlib.pyplot as plt

    before = len(plt.get_fignums())
    time_series_png(tmp_path / "a.png", T, [Panel("x", "m", {"x": T})])
    xy_path_png(tmp_path / "b.png", {"p": np.zeros((3, 2))})
    phase_bars_png(tmp_path / "c.png", ["a"], [1.0], "s")
    curve_with_paper_values_png(tmp_path / "d.png", T, T, np.zeros((1, 2)), "x", "y")
    assert len(plt.get_fignums()) == before
