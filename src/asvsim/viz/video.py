"""Writing pictures as an MP4 video and, on request, as numbered PNG files.

H.264 through PyAV: the encoder ships inside the wheel, no system ffmpeg.

The encoder runs on one thread so that a recorded run costs one core, and its output is the same
for the same pictures.
"""

from __future__ import annotations

import math
import os
from fractions import Fraction
from pathlib import Path
from types import TracebackType
from typing import Any

import numpy as np

from asvsim.datasets.io import can_create_in
from asvsim.viz.composite import check_size

#: x264 settings: quality-based (CRF) at a fast preset.
X264_OPTIONS = {"preset": "veryfast", "crf": "23", "threads": "1"}


def check_fps(fps: float) -> float:
    """A frame rate in [1, 120] frames/s."""
    if isinstance(fps, bool) or not isinstance(fps, int | float) or not math.isfinite(fps) or not 1 <= fps <= 120:
        raise ValueError(f"video fps must be in [1, 120] frames/s, got {fps!r}")
    return float(fps)


def check_writable(path: str | os.PathLike) -> Path:
    """The file `path` can be created (its folder exists or can be made, and is writable); writes nothing."""
    p = Path(path)
    if str(path).strip() == "" or p.is_dir():
        raise ValueError(f"video path {str(path)!r} must name a file, not a folder")
    q = p.absolute().parent
    while not q.exists():
        q = q.parent
    if not q.is_dir() or not can_create_in(q):
        raise ValueError(f"video path {str(path)!r}: {str(q)!r} is not a writable folder")
    return p


class VideoWriter:
    """An MP4 (H.264, yuv420p) of equally spaced pictures; optionally also PNG frames.

    Args:
        path: the .mp4 file.
        fps: frames per second of the video (1 to 120).
        size: (width, height) in px, even, 64 to 4096.
        png_dir: also write each picture as `png_dir/frame_000000.png`, ... (None: not).

    Use as a context manager, or call `close()`: the file is complete only after it.
    """

    def __init__(
        self, path: str | os.PathLike, fps: float, size: tuple[int, int], *, png_dir: str | os.PathLike | None = None
    ) -> None:
        import av

        self.path = check_writable(path)
        self.fps = check_fps(fps)
        self.width, self.height = check_size(size)
        self.png_dir = None if png_dir is None else Path(png_dir)
        self.path.parent.mkdir(parents=True, exist_ok=True)
        if self.png_dir is not None:
            self.png_dir.mkdir(parents=True, exist_ok=True)
        self._container: Any = av.open(str(self.path), mode="w", format="mp4")
        rate = Fraction(self.fps).limit_denominator(1001)
        self._stream = self._container.add_stream("libx264", rate=rate, options=dict(X264_OPTIONS))
        self._stream.width, self._stream.height = self.width, self.height
        self._stream.pix_fmt = "yuv420p"
        self._stream.codec_context.thread_count = 1
        self.frames = 0
        self._av = av

    def write(self, picture: np.ndarray) -> None:
        """Append one (height, width, 3) uint8 RGB picture."""
        a = np.asarray(picture)
        if a.shape != (self.height, self.width, 3) or a.dtype != np.uint8:
            raise ValueError(f"picture must be ({self.height}, {self.width}, 3) uint8, got {a.shape} {a.dtype}")
        frame = self._av.VideoFrame.from_ndarray(np.ascontiguousarray(a), format="rgb24")
        for packet in self._stream.encode(frame):
            self._container.mux(packet)
        if self.png_dir is not None:
            from PIL import Image

            Image.fromarray(a).save(self.png_dir / f"frame_{self.frames:06d}.png")
        self.frames += 1

    def close(self) -> None:
        """Flush the encoder and finish the file."""
        if self._container is None:
            return
        for packet in self._stream.encode():
            self._container.mux(packet)
        self._container.close()
        self._container = None

    def __enter__(self) -> VideoWriter:
        return self

    def __exit__(
        self, exc_type: type[BaseException] | None, exc: BaseException | None, tb: TracebackType | None
    ) -> None:
        self.close()
