"""Playing a recording back: an MCAP file made by `McapSink`, drawn again into a video.

`asvsim replay FILE.mcap --video out.mp4` uses it.

The map comes from the `/asvsim/scene` message and each frame from `/asvsim/frame`; the radar
panel shows the latest `/<ego>/radar` image at or before the frame's time.
"""

from __future__ import annotations

import io
import json
import os
from collections.abc import Iterator
from pathlib import Path
from typing import Any

import numpy as np

from asvsim.viz.codec import frame_from_json, scene_from_json
from asvsim.viz.frame import FrameInputs
from asvsim.world.scene import Scene


class RecordingError(ValueError):
    """A file that is not a recording asvsim can play back (the message says why)."""


def _decode_png(data: bytes) -> np.ndarray:
    from PIL import Image

    return np.asarray(Image.open(io.BytesIO(data)).convert("RGB"))


def mcap_frames(path: str | os.PathLike) -> tuple[Scene, Iterator[FrameInputs]]:
    """The scene and the frames (in time order) of an asvsim MCAP recording.

    Raises:
        RecordingError: the file is missing, not MCAP, or holds no asvsim scene.
    """
    from mcap.exceptions import McapError
    from mcap.reader import make_reader

    p = Path(path)
    if not p.is_file():
        raise RecordingError(f"recording {str(path)!r} does not exist or is not a file")
    try:
        with open(p, "rb") as fh:
            scene = None
            for _schema, _ch, msg in make_reader(fh).iter_messages(topics=["/asvsim/scene"]):
                scene = scene_from_json(json.loads(msg.data))
                break
    except (McapError, ValueError, KeyError, EOFError) as exc:
        raise RecordingError(f"recording {str(path)!r} is not a readable MCAP file: {exc}") from exc
    if scene is None:
        raise RecordingError(f"recording {str(path)!r} has no /asvsim/scene message (not made by asvsim)")

    def frames() -> Iterator[FrameInputs]:
        from mcap_protobuf.decoder import DecoderFactory

        factory = DecoderFactory()
        decoders: dict[int, Any] = {}
        radar: np.ndarray | None = None
        with open(p, "rb") as fh:
            for schema, channel, msg in make_reader(fh).iter_messages(log_time_order=True):
                topic = channel.topic
                if topic.endswith("/radar") and schema is not None:
                    if schema.id not in decoders:
                        decoders[schema.id] = factory.decoder_for(channel.message_encoding, schema)
                    radar = _decode_png(decoders[schema.id](msg.data).data)
                elif topic == "/asvsim/frame":
                    yield frame_from_json(json.loads(msg.data), radar_image=radar)

    return scene, frames()


def replay_to_video(
    path: str | os.PathLike,
    video: str | os.PathLike,
    *,
    fps: float = 10.0,
    size: tuple[int, int] = (1280, 720),
    progress: Any = None,
) -> int:
    """Draw every frame of a recording into an MP4; returns the number of frames written."""
    from asvsim.viz.composite import Compositor
    from asvsim.viz.video import VideoWriter

    scene, frames = mcap_frames(path)
    comp = Compositor(scene, size)
    n = 0
    with VideoWriter(video, fps, size) as w:
        for f in frames:
            w.write(comp.compose(f))
            n += 1
            if progress is not None:
                progress(1)
    if n == 0:
        raise RecordingError(f"recording {str(path)!r} has no /asvsim/frame messages")
    return n
