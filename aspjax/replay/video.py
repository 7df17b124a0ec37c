"""Writing frames to a video file: GIF through Pillow, MP4 (H.264) through imageio with the
ffmpeg binary that the imageio-ffmpeg wheel bundles (no system ffmpeg)."""

from __future__ import annotations

import pathlib
from typing import Iterable

import numpy as np

FORMATS = (".gif", ".mp4")


def write_video(path: str | pathlib.Path, frames: Iterable[np.ndarray], fps: float) -> int:
    """Write RGB frames (H, W, 3) uint8 to ``path`` (.gif or .mp4), played at ``fps``;
    returns the number of frames. MP4 frames are streamed to the encoder; a GIF is built in
    memory (Pillow writes it whole), so keep GIFs short."""
    path = pathlib.Path(path)
    if path.suffix == ".gif":
        from PIL import Image

        images = [Image.fromarray(f).quantize(colors=64, method=Image.Quantize.MEDIANCUT, dither=Image.Dither.NONE) for f in frames]
        images[0].save(path, save_all=True, append_images=images[1:], duration=round(1000 / fps), loop=0, optimize=True)
        return len(images)
    if path.suffix == ".mp4":
        import imageio.v2 as imageio

        count = 0
        with imageio.get_writer(path, format="FFMPEG", fps=fps, codec="libx264", quality=7, pixelformat="yuv420p", macro_block_size=16) as writer:
            for frame in frames:
                writer.append_data(frame)
                count += 1
        return count
    raise ValueError(f"{path}: unknown video format {path.suffix!r}; use one of {', '.join(FORMATS)}")
