"""Video: replay recorded states through ``mujoco.Renderer`` and write an mp4 with mediapy.

Rendering happens after the run, from the recording, so it never perturbs or slows the
physics, and any camera can be re-rendered later from ``timeseries.npz``.
"""

from __future__ import annotations

import sys
from collections.abc import Iterator, Mapping
from pathlib import Path

import mujoco
import numpy as np
from tqdm import tqdm

from biosim.core.record import replay
from biosim.core.schema import CameraConfig
from biosim.errors import ConfigError


def frame_indices(time: np.ndarray, fps: int, playback_speed: float = 1.0) -> np.ndarray:
    """Indices of the recorded samples nearest to each frame time ``k * playback_speed / fps``."""
    if len(time) == 0:
        return np.zeros(0, dtype=int)
    t_frames = np.arange(time[0], time[-1] + 1e-12, playback_speed / fps)
    idx = np.searchsorted(time, t_frames)
    idx = np.clip(idx, 0, len(time) - 1)
    prev = np.clip(idx - 1, 0, len(time) - 1)
    take_prev = np.abs(time[prev] - t_frames) <= np.abs(time[idx] - t_frames)
    return np.where(take_prev, prev, idx)


def make_camera(model: mujoco.MjModel, cam: CameraConfig) -> mujoco.MjvCamera | int:
    """An ``MjvCamera`` for ``track``/``fixed`` modes, or a model camera id for ``named``."""
    if cam.mode == "named":
        cid = mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_CAMERA, cam.name) if cam.name else -1
        if cid < 0:
            names = [model.camera(i).name or f"#{i}" for i in range(model.ncam)]
            expected = (
                "the name of one of the model's cameras: " + _name_list(names)
                if names
                else "a named camera, but this model has none (use mode track or fixed)"
            )
            raise ConfigError("output.camera.name", cam.name, expected)
        return cid
    c = mujoco.MjvCamera()
    c.distance = cam.distance
    c.azimuth = cam.azimuth_deg
    c.elevation = cam.elevation_deg
    if cam.mode == "track":
        bid = mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_BODY, cam.body) if cam.body else 1
        if bid < 0:
            bodies = [model.body(i).name or f"#{i}" for i in range(1, model.nbody)]
            raise ConfigError(
                "output.camera.body",
                cam.body,
                "the name of a body of the model: " + _name_list(bodies),
            )
        c.type = mujoco.mjtCamera.mjCAMERA_TRACKING
        c.trackbodyid = bid
    else:
        c.type = mujoco.mjtCamera.mjCAMERA_FREE
        c.lookat[:] = cam.lookat
    return c


def _name_list(names: list[str], limit: int = 20) -> str:
    shown = ", ".join(names[:limit])
    return shown + (f" ... ({len(names)} in all)" if len(names) > limit else "")


def render_frames(
    model: mujoco.MjModel,
    arrays: Mapping[str, np.ndarray],
    cam: CameraConfig,
    width: int,
    height: int,
    fps: int,
    playback_speed: float = 1.0,
    shadows: bool = True,
    scene_option: mujoco.MjvOption | None = None,
    progress: bool = False,
) -> Iterator[np.ndarray]:
    """Yield RGB frames ``(height, width, 3)`` uint8 of the recording at ``fps``.

    ``progress`` shows a tqdm bar of the frames on stderr (as the physics loop's).
    """
    # The offscreen buffer is a visual setting: enlarging it changes no physics.
    model.vis.global_.offwidth = max(model.vis.global_.offwidth, width)
    model.vis.global_.offheight = max(model.vis.global_.offheight, height)
    data = mujoco.MjData(model)
    camera = make_camera(model, cam)
    indices = frame_indices(arrays["time"], fps, playback_speed)
    bar = tqdm(
        total=len(indices),
        disable=not progress,
        unit="frame",
        file=sys.stderr,
        mininterval=0.5,
        leave=False,
    )
    with bar, mujoco.Renderer(model, height=height, width=width) as renderer:
        for i in indices:
            replay(model, arrays, int(i), data)
            renderer.update_scene(data, camera=camera, scene_option=scene_option)
            renderer.scene.flags[mujoco.mjtRndFlag.mjRND_SHADOW] = shadows
            yield renderer.render().copy()
            bar.update()


def write_video(path: Path, frames: Iterator[np.ndarray], fps: int) -> int:
    """Write frames with mediapy using imageio-ffmpeg's bundled binary. Returns frame count.

    H.264 in yuv420p, the pixel format every player decodes (frame sizes must be even;
    :class:`~biosim.core.schema.OutputConfig` enforces it).
    """
    import imageio_ffmpeg
    import mediapy

    mediapy.set_ffmpeg(imageio_ffmpeg.get_ffmpeg_exe())
    first = next(frames, None)
    if first is None:
        return 0
    h, w = first.shape[:2]
    with mediapy.VideoWriter(
        path, shape=(h, w), fps=fps, codec="h264", crf=23, encoded_format="yuv420p"
    ) as writer:
        writer.add_image(first)
        n = 1
        for frame in frames:
            writer.add_image(frame)
            n += 1
    return n
