"""Camera data: one capture, a sensor's captures, segmentation ids and ASVSim's colour map.

One capture is a `CameraData`, a sensor's captures a `CameraCaptures`; this is the data of the
camera's config / sensor / data triple.

Segmentation ids: 0 is the sky, 1 the water surface, and scene object i (`objects[i]`, the
`TriangleMesh.object_index` of its triangles) has id i + 2. The segmentation colour of id k is row k
of `segmentation_colormap()` (documented there), which is row k of the `colormap.npy` ASVSim's client
returns from `simGetSegmentationColorMap()`; `segmentation_names(objects)` lists the names in id
order ("Sky", "Water", then the object names), which is what `simListInstanceSegmentationObjects`
returns. Arrays are top row first; frames world NED.
"""

from __future__ import annotations

from collections.abc import Iterator, Sequence
from dataclasses import dataclass
from functools import lru_cache

import numpy as np

from asvsim.sensors.camera.config import SUPPORTED_IMAGE_TYPES, ImageType
from asvsim.sensors.camera.render import View
from asvsim.sensors.frames import quaternion_from_rotation
from asvsim.world.scene import SceneObject

SEG_SKY = 0
SEG_WATER = 1
SEG_OBJECT_OFFSET = 2

#: The 140 channel levels of ASVSim's segmentation colour map, in the order the map introduces
#: them (a fact read from the client's `colormap.npy`: level k first appears in row k**3).
ASVSIM_COLOR_LEVELS = (
    255, 127, 191, 95, 159, 223, 79, 110, 143, 175, 207, 239, 86, 102, 119, 135, 151, 167, 183, 199,
    215, 231, 247, 83, 90, 98, 106, 114, 122, 131, 139, 147, 155, 163, 171, 179, 187, 195, 203, 211,
    219, 227, 235, 243, 251, 81, 85, 88, 93, 96, 101, 105, 109, 113, 117, 120, 125, 129, 133, 137, 141,
    145, 153, 157, 161, 165, 169, 173, 177, 181, 185, 189, 193, 197, 201, 205, 209, 213, 217, 221, 225,
    229, 233, 237, 241, 245, 249, 253, 150, 152, 154, 156, 158, 160, 162, 164, 166, 168, 170, 172, 174,
    176, 178, 180, 182, 184, 186, 188, 190, 192, 194, 196, 198, 200, 202, 204, 206, 208, 210, 212, 214,
    216, 218, 220, 222, 224, 226, 228, 230, 232, 234, 236, 238, 240, 242, 244, 246, 248, 250, 252,
)  # fmt: skip
#: Rows of the whole colour map (140 ** 3).
COLORMAP_SIZE = len(ASVSIM_COLOR_LEVELS) ** 3


def _shell_indices(k: int) -> np.ndarray:
    """Level-index triples (r, g, b) of shell k: every triple whose largest index is k, in map order.

    The triples with index k in the channels of `mask` (bits r = 4, g = 2, b = 1) come in order of
    mask 1 .. 7; inside one mask the other channels run over 0 .. k-1 lexicographically (r slowest).
    """
    if k == 0:
        return np.zeros((1, 3), dtype=np.int64)
    blocks = []
    for mask in range(1, 8):
        new = [(mask >> 2) & 1, (mask >> 1) & 1, mask & 1]
        n_old = 3 - sum(new)
        grids = np.meshgrid(*([np.arange(k)] * n_old), indexing="ij") if n_old else []
        old = [g.reshape(-1) for g in grids]
        rows = len(old[0]) if old else 1
        cols, it = [], iter(old)
        for is_new in new:
            cols.append(np.full(rows, k) if is_new else next(it))
        blocks.append(np.stack(cols, axis=1))
    return np.concatenate(blocks)


@lru_cache(maxsize=4)
def _colormap_shells(n_shells: int) -> np.ndarray:
    levels = np.array(ASVSIM_COLOR_LEVELS, dtype=np.uint8)
    idx = np.concatenate([_shell_indices(k) for k in range(n_shells)])
    arr = levels[idx]
    arr.setflags(write=False)
    return arr


def segmentation_colormap(n: int) -> np.ndarray:
    """The first `n` rows of ASVSim's segmentation colour map, (n, 3) uint8 RGB, all rows distinct.

    Row i is the colour the server paints segmentation id i with, and the row i of the array the
    client's `simGetSegmentationColorMap()` returns. The map is a cube of 140 channel levels
    (`ASVSIM_COLOR_LEVELS`) walked in shells: shell k holds every (r, g, b) whose largest level
    index is k (rows k**3 .. (k+1)**3 - 1), in the order `_shell_indices` documents. Row 0 is
    (255, 255, 255), row 1 (255, 255, 127), row 8 (255, 255, 191).
    """
    if isinstance(n, bool) or not isinstance(n, int | np.integer) or not 0 <= n <= COLORMAP_SIZE:
        raise ValueError(f"n must be an integer in [0, {COLORMAP_SIZE}] (rows of the colour map), got {n!r}")
    n = int(n)
    shells = 1
    while shells**3 < n:
        shells += 1
    return _colormap_shells(shells)[:n]


def segmentation_names(objects: Sequence[SceneObject]) -> list[str]:
    """Object names in segmentation-id order: "Sky", "Water", then `objects[i].name` (id i + 2)."""
    return ["Sky", "Water"] + [o.name for o in objects]



@dataclass(frozen=True)
class CameraData:
    """One capture of one camera (arrays top row first).

    Attributes:
        camera_name: canonical camera name.
        time_s: simulation time of the capture, s.
        view: the rendered `View` (pose, intrinsics).
        rgb: (H, W, 3) uint8 Scene image, or None when not captured.
        depth_planar: (H, W) float32 metres along the optical axis (inf: sky), or None.
        ids: (H, W) int32 segmentation ids (0 sky, 1 water, object i -> i + 2), or None.
        normals_n: (H, W, 3) float32 world-NED unit normals (0 where sky), or None.
    """

    camera_name: str
    time_s: float
    view: View
    rgb: np.ndarray | None = None
    depth_planar: np.ndarray | None = None
    ids: np.ndarray | None = None
    normals_n: np.ndarray | None = None

    @property
    def orientation_wxyz(self) -> np.ndarray:
        """Camera-to-world NED rotation as a unit quaternion (w, x, y, z)."""
        return quaternion_from_rotation(np.asarray(self.view.rotation_nc, dtype=float))

    def _need(self, attr: str) -> np.ndarray:
        val = getattr(self, attr)
        if val is None:
            raise ValueError(f"this capture has no {attr}; capture it with that image type")
        return val

    def depth_perspective(self) -> np.ndarray:
        """(H, W) float32 distance from the camera centre to the surface, metres (inf: sky)."""
        d = self._need("depth_planar").astype(np.float64)
        scale = np.linalg.norm(self.view.rays_c(), axis=-1)
        return (d * scale).astype(np.float32)

    def depth_vis(self) -> np.ndarray:
        """(H, W) float32 DepthVis: planar depth / 100 m clipped to [0, 1] (black 0 m, white 100 m)."""
        return np.clip(self._need("depth_planar") / 100.0, 0.0, 1.0).astype(np.float32)

    def segmentation_rgb(self) -> np.ndarray:
        """(H, W, 3) uint8 Segmentation image: id k -> `segmentation_colormap()[k]`."""
        ids = self._need("ids")
        cmap = segmentation_colormap(int(ids.max()) + 1 if ids.size else 1)
        return cmap[ids]

    def surface_normals_rgb(self) -> np.ndarray:
        """(H, W, 3) uint8 SurfaceNormals: world-NED normal n -> round((n + 1) / 2 * 255)."""
        n = self._need("normals_n")
        return np.round((n.astype(np.float64) + 1.0) * 127.5).clip(0, 255).astype(np.uint8)

    def image(self, image_type: int) -> np.ndarray:
        """The AirSim image of `image_type`.

        uint8 (H, W, 3) for Scene / Segmentation / SurfaceNormals / DepthVis (grey replicated),
        float32 (H, W) for DepthPlanar and DepthPerspective (metres). Raises ValueError for
        unsupported types.
        """
        it = _check_image_type(image_type)
        if it == ImageType.SCENE:
            return self._need("rgb")
        if it == ImageType.DEPTH_PLANAR:
            return self._need("depth_planar")
        if it == ImageType.DEPTH_PERSPECTIVE:
            return self.depth_perspective()
        if it == ImageType.DEPTH_VIS:
            g = np.round(self.depth_vis() * 255.0).astype(np.uint8)
            return np.repeat(g[..., None], 3, axis=2)
        if it == ImageType.SEGMENTATION:
            return self.segmentation_rgb()
        return self.surface_normals_rgb()

    def image_float(self, image_type: int) -> np.ndarray:
        """(H, W) float32 image as AirSim's `pixels_as_float` (first channel for colour types)."""
        it = _check_image_type(image_type)
        if it in (ImageType.DEPTH_PLANAR, ImageType.DEPTH_PERSPECTIVE):
            return self.image(it)
        if it == ImageType.DEPTH_VIS:
            return self.depth_vis()
        return self.image(it)[..., 0].astype(np.float32)


def _check_image_type(image_type: int) -> ImageType:
    try:
        it = ImageType(int(image_type))
    except (ValueError, TypeError) as exc:
        raise ValueError(f"image_type must be one of {[int(t) for t in ImageType]}, got {image_type!r}") from exc
    if it not in SUPPORTED_IMAGE_TYPES:
        raise ValueError(
            f"image_type {int(it)} ({it.name}) is not rendered; supported: {[int(t) for t in SUPPORTED_IMAGE_TYPES]}"
        )
    return it


_OUTPUTS_FOR_TYPE = {
    ImageType.SCENE: "rgb",
    ImageType.DEPTH_PLANAR: "depth",
    ImageType.DEPTH_PERSPECTIVE: "depth",
    ImageType.DEPTH_VIS: "depth",
    ImageType.SEGMENTATION: "ids",
    ImageType.SURFACE_NORMALS: "normals",
}


def outputs_for(image_types: Sequence[int]) -> tuple[str, ...]:
    """The renderer outputs ("rgb", "ids", "depth", "normals") needed for some image types."""
    return tuple(sorted({_OUTPUTS_FOR_TYPE[_check_image_type(t)] for t in image_types}))


@dataclass(frozen=True)
class CameraCaptures:
    """What a `CameraSensor` captured at one update: one `CameraData` per camera.

    Reads like a read-only mapping from camera name to capture (`data["front_center"]`,
    `set(data)` gives the names, `len(data)`), typed and immutable.

    Attributes:
        time_s: simulation time of the captures, s.
        captures: the captures, in the rig's camera order.
    """

    time_s: float
    captures: tuple[CameraData, ...]

    @property
    def names(self) -> tuple[str, ...]:
        """Camera names, in order."""
        return tuple(c.camera_name for c in self.captures)

    def __getitem__(self, name: str) -> CameraData:
        for c in self.captures:
            if c.camera_name == name:
                return c
        raise KeyError(f"no capture of camera {name!r}; cameras: {list(self.names)}")

    def __contains__(self, name: object) -> bool:
        return name in self.names

    def __iter__(self) -> Iterator[str]:
        return iter(self.names)

    def __len__(self) -> int:
        return len(self.captures)
