"""Shared test setup for tests/ and biosim/systems/*/tests/.

Headless GL is chosen before anything imports mujoco, MuJoCo's warnings go to stderr (not to
a MUJOCO_LOG.TXT in the working tree), and every test runs from the repository root, where
configs/ and models/ live.
"""

from __future__ import annotations

from pathlib import Path

import pytest

from biosim._gl import ensure_headless_gl

ensure_headless_gl()

from biosim.core.loop import route_mujoco_warnings_to_stderr  # noqa: E402

REPO = Path(__file__).resolve().parent

route_mujoco_warnings_to_stderr()


@pytest.fixture(autouse=True)
def _repo_cwd(monkeypatch: pytest.MonkeyPatch) -> None:
    monkeypatch.chdir(REPO)
