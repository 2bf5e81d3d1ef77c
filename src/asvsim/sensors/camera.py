"""Cameras: configuration, sensor and data (RGB, depth, segmentation, surface normals).

Config / sensor / data triple:

- `CameraConfig` (frozen): name, resolution, horizontal FOV, mount pose on the vessel (body frame).
  `default_vessel_cameras()` gives ASVSim's five vessel cameras (reference rpc-api §3.2):
  `front_center` ("0", "", "fpv"), `front_right` ("1"), `front_left` ("2"), `bottom_center` ("3"),
  `back_center` ("4"); `resolve_camera_name()` maps the aliases.
- `CameraRig`: renders the cameras of one vessel in a scene (static mesh uploaded once, dynamic meshes
  per capture) with `asvsim.sensors.camera_render.Renderer` (moderngl, EGL).
- `CameraData`: one capture; `image(ImageType)` gives each of AirSim's image types.

Frames: world NED; vessel body x forward, y starboard, z down; camera frame x forward (optical axis),
y right, z down (AirSim). A mount rotation is roll-pitch-yaw (rad) of the camera frame relative to the
body frame, applied as R_bc = Rz(yaw) Ry(pitch) Rx(roll) (right-handed about the z-down axes, so a
positive pitch raises the optical axis and a positive yaw turns it to starboard, as AirSim's);
`bottom_center` has pitch -pi/2 and looks straight down.

Segmentation ids: 0 is the sky, 1 the water surface, and scene object i (`objects[i]`, the
`TriangleMesh.object_index` of its triangles) has id i + 2. The segmentation colour of id k is row k
of `segmentation_colormap()` (documented there); `segmentation_names(objects)` lists the names in id
order ("Sky", "Water", then the object names), which is what `simListInstanceSegmentationObjects`
returns.
"""

from __future__ import annotations

import enum
import hashlib
import math
from collections.abc import Sequence
from dataclasses import dataclass, field
from functools import lru_cache

import numpy as np

from asvsim.sensors.camera_render import Lighting, Renderer, RenderOutput, View
from asvsim.world.scene import SceneObject, SemanticClass, TriangleMesh

SEG_SKY = 0
SEG_WATER = 1
SEG_OBJECT_OFFSET = 2


class ImageType(enum.IntEnum):
    """AirSim/ASVSim image type ids (reference rpc-api §3.4)."""

    SCENE = 0
    DEPTH_PLANAR = 1
    DEPTH_PERSPECTIVE = 2
    DEPTH_VIS = 3
    DISPARITY_NORMALIZED = 4
    SEGMENTATION = 5
    SURFACE_NORMALS = 6
    INFRARED = 7
    OPTICAL_FLOW = 8
    OPTICAL_FLOW_VIS = 9
    ANNOTATION = 10


SUPPORTED_IMAGE_TYPES = (
    ImageType.SCENE,
    ImageType.DEPTH_PLANAR,
    ImageType.DEPTH_PERSPECTIVE,
    ImageType.DEPTH_VIS,
    ImageType.SEGMENTATION,
    ImageType.SURFACE_NORMALS,
)

# Canonical camera name -> aliases (reference rpc-api §3.2).
CAMERA_ALIASES: dict[str, tuple[str, ...]] = {
    "front_center": ("0", "", "fpv"),
    "front_right": ("1",),
    "front_left": ("2",),
    "bottom_center": ("3",),
    "back_center": ("4",),
}


def resolve_camera_name(name: str) -> str:
    """The canonical name of a built-in camera alias ("0" -> "front_center"); other names unchanged."""
    for canon, aliases in CAMERA_ALIASES.items():
        if name == canon or name in aliases:
            return canon
    return name


def _rot_rpy(roll: float, pitch: float, yaw: float) -> np.ndarray:
    cr, sr, cp, sp, cy, sy = (
        math.cos(roll),
        math.sin(roll),
        math.cos(pitch),
        math.sin(pitch),
        math.cos(yaw),
        math.sin(yaw),
    )
    rz = np.array([[cy, -sy, 0.0], [sy, cy, 0.0], [0.0, 0.0, 1.0]])
    ry = np.array([[cp, 0.0, sp], [0.0, 1.0, 0.0], [-sp, 0.0, cp]])
    rx = np.array([[1.0, 0.0, 0.0], [0.0, cr, -sr], [0.0, sr, cr]])
    return rz @ ry @ rx


@dataclass(frozen=True)
class CameraConfig:
    """One camera: resolution, field of view and mount pose on the vessel.

    Attributes:
        name: camera name (canonical or any string for extra cameras).
        width, height: image size, pixels, in [1, 8192] (AirSim default 256 x 144).
        fov_rad: horizontal field of view, rad, in (0, pi) (AirSim FOV_Degrees 90 -> pi/2).
        p_sensor_b: mount position in the vessel body frame (x fwd, y starboard, z down), metres.
        rpy_rad: mount roll, pitch, yaw of the camera relative to the body, rad. AirSim sign
            convention: positive pitch raises the optical axis, positive yaw turns it to starboard.
        near_m, far_m: render clip distances, metres (meshes beyond far_m are not drawn; water and
            sky are unbounded).
    """

    name: str = "front_center"
    width: int = 256
    height: int = 144
    fov_rad: float = math.pi / 2
    p_sensor_b: tuple[float, float, float] = (0.0, 0.0, -2.0)
    rpy_rad: tuple[float, float, float] = (0.0, 0.0, 0.0)
    near_m: float = 0.05
    far_m: float = 20000.0

    def __post_init__(self) -> None:
        for fname in ("width", "height"):
            val = getattr(self, fname)
            if isinstance(val, bool) or not isinstance(val, int | np.integer) or not 1 <= val <= 8192:
                raise ValueError(f"CameraConfig.{fname} must be an integer in [1, 8192] pixels, got {val!r}")
        if not (isinstance(self.fov_rad, float | int) and 0.0 < self.fov_rad < math.pi):
            raise ValueError(f"CameraConfig.fov_rad must be in (0, pi) rad, got {self.fov_rad!r}")
        for fname in ("p_sensor_b", "rpy_rad"):
            val = np.asarray(getattr(self, fname), dtype=float)
            if val.shape != (3,) or not np.all(np.isfinite(val)):
                raise ValueError(f"CameraConfig.{fname} must be 3 finite numbers, got {getattr(self, fname)!r}")
        if not 0.0 < self.near_m < self.far_m:
            raise ValueError(
                f"CameraConfig.near_m/far_m must satisfy 0 < near_m < far_m, got {self.near_m!r}, {self.far_m!r}"
            )

    @staticmethod
    def from_settings(name: str, cam: dict, capture: dict | None = None) -> CameraConfig:
        """From an AirSim settings.json camera block (X, Y, Z in m; Roll, Pitch, Yaw in degrees) and
        a CaptureSettings entry (Width, Height, FOV_Degrees). Missing keys take AirSim's defaults."""
        capture = capture or {}
        try:
            return CameraConfig(
                name=name,
                width=int(capture.get("Width", 256)),
                height=int(capture.get("Height", 144)),
                fov_rad=math.radians(float(capture.get("FOV_Degrees", 90.0))),
                p_sensor_b=(float(cam.get("X", 0.0)), float(cam.get("Y", 0.0)), float(cam.get("Z", -2.0))),
                rpy_rad=tuple(math.radians(float(cam.get(k, 0.0))) for k in ("Roll", "Pitch", "Yaw")),
            )
        except (TypeError, ValueError) as exc:
            raise ValueError(f"camera {name!r}: {exc}") from exc

    def rotation_bc(self) -> np.ndarray:
        """(3, 3) rotation from the camera frame to the vessel body frame."""
        roll, pitch, yaw = self.rpy_rad
        return _rot_rpy(roll, pitch, yaw)

    def with_resolution(self, width: int, height: int, fov_rad: float | None = None) -> CameraConfig:
        """A copy with another resolution (and optionally FOV)."""
        return CameraConfig(
            self.name,
            width,
            height,
            self.fov_rad if fov_rad is None else fov_rad,
            self.p_sensor_b,
            self.rpy_rad,
            self.near_m,
            self.far_m,
        )


def default_vessel_cameras(
    width: int = 256,
    height: int = 144,
    fov_rad: float = math.pi / 2,
    length_m: float = 5.0,
    mast_height_m: float = 2.0,
) -> tuple[CameraConfig, ...]:
    """ASVSim's five built-in vessel cameras for a hull of `length_m`.

    front_center at the bow (x = 0.4 L) at `mast_height_m` above the water, looking ahead;
    front_right / front_left 0.25 m to either side of it (a stereo pair, same orientation);
    bottom_center amidships looking straight down; back_center at the stern (x = -0.4 L) looking aft.
    """
    h = -float(mast_height_m)
    xf, xb = 0.4 * length_m, -0.4 * length_m
    mk = lambda n, p, rpy: CameraConfig(n, width, height, fov_rad, p, rpy)  # noqa: E731
    return (
        mk("front_center", (xf, 0.0, h), (0.0, 0.0, 0.0)),
        mk("front_right", (xf, 0.25, h), (0.0, 0.0, 0.0)),
        mk("front_left", (xf, -0.25, h), (0.0, 0.0, 0.0)),
        mk("bottom_center", (0.0, 0.0, h), (0.0, -math.pi / 2, 0.0)),
        mk("back_center", (xb, 0.0, h), (0.0, 0.0, math.pi)),
    )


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


_CLASS_ALBEDO: dict[SemanticClass, tuple[float, float, float]] = {
    SemanticClass.UNKNOWN: (0.5, 0.5, 0.5),
    SemanticClass.LAND: (0.30, 0.38, 0.18),
    SemanticClass.QUAY_WALL: (0.45, 0.43, 0.40),
    SemanticClass.BUILDING: (0.62, 0.48, 0.38),
    SemanticClass.BRIDGE: (0.55, 0.55, 0.52),
    SemanticClass.PIER: (0.40, 0.38, 0.35),
    SemanticClass.BUOY: (0.85, 0.30, 0.05),
    SemanticClass.VESSEL: (0.80, 0.80, 0.78),
    SemanticClass.VEGETATION: (0.12, 0.32, 0.08),
    SemanticClass.CRANE: (0.85, 0.65, 0.05),
    SemanticClass.LOCK: (0.42, 0.40, 0.38),
    SemanticClass.JETTY: (0.45, 0.33, 0.22),
    SemanticClass.WATER: (0.03, 0.12, 0.16),
    SemanticClass.SKY: (0.6, 0.7, 0.9),
}


def object_albedo(obj: SceneObject | None) -> np.ndarray:
    """(3,) linear RGB of an object: its class colour, brightness varied by up to +-20 % and each
    channel by +-5 % per name (stable hash of the name)."""
    if obj is None:
        return np.array(_CLASS_ALBEDO[SemanticClass.VESSEL])
    base = np.array(_CLASS_ALBEDO.get(SemanticClass(obj.semantic), (0.5, 0.5, 0.5)))
    h = hashlib.sha256(obj.name.encode()).digest()
    b = np.frombuffer(h[:4], dtype=np.uint8) / 255.0
    var = (0.8 + 0.4 * b[0]) * (0.95 + 0.1 * b[1:])  # brightness +-20 %, hue +-5 % per channel
    return np.clip(base * var, 0.0, 1.0)


def mesh_ids_albedo(mesh: TriangleMesh, objects: Sequence[SceneObject]) -> tuple[np.ndarray, np.ndarray]:
    """Per-triangle segmentation ids (object_index + 2) and albedo (T, 3) of a mesh."""
    oi = np.asarray(mesh.object_index, dtype=np.int64)
    table = np.array([object_albedo(o) for o in objects] + [object_albedo(None)]).reshape(-1, 3)
    safe = np.where((oi >= 0) & (oi < len(objects)), oi, len(objects))
    return (oi + SEG_OBJECT_OFFSET).astype(np.int32), table[safe]


def camera_pose_n(cfg: CameraConfig, eta_n: np.ndarray, z_n: float = 0.0) -> tuple[np.ndarray, np.ndarray]:
    """World pose (position_n (3,), rotation_nc (3, 3)) of a camera on a vessel at eta = (x, y, psi).

    The vessel is upright (roll = pitch = 0) with its body origin at NED height `z_n`.
    """
    x, y, psi = (float(v) for v in np.asarray(eta_n, dtype=float)[:3])
    r_nb = _rot_rpy(0.0, 0.0, psi)
    pos = np.array([x, y, z_n]) + r_nb @ np.asarray(cfg.p_sensor_b, dtype=float)
    return pos, r_nb @ cfg.rotation_bc()


def _as_quat_wxyz(r: np.ndarray) -> np.ndarray:
    """Unit quaternion (w, x, y, z) of a rotation matrix (Shepperd's method)."""
    t = np.trace(r)
    if t > 0:
        s = math.sqrt(t + 1.0) * 2
        q = [0.25 * s, (r[2, 1] - r[1, 2]) / s, (r[0, 2] - r[2, 0]) / s, (r[1, 0] - r[0, 1]) / s]
    elif r[0, 0] > r[1, 1] and r[0, 0] > r[2, 2]:
        s = math.sqrt(1.0 + r[0, 0] - r[1, 1] - r[2, 2]) * 2
        q = [(r[2, 1] - r[1, 2]) / s, 0.25 * s, (r[0, 1] + r[1, 0]) / s, (r[0, 2] + r[2, 0]) / s]
    elif r[1, 1] > r[2, 2]:
        s = math.sqrt(1.0 + r[1, 1] - r[0, 0] - r[2, 2]) * 2
        q = [(r[0, 2] - r[2, 0]) / s, (r[0, 1] + r[1, 0]) / s, 0.25 * s, (r[1, 2] + r[2, 1]) / s]
    else:
        s = math.sqrt(1.0 + r[2, 2] - r[0, 0] - r[1, 1]) * 2
        q = [(r[1, 0] - r[0, 1]) / s, (r[0, 2] + r[2, 0]) / s, (r[1, 2] + r[2, 1]) / s, 0.25 * s]
    q = np.array(q)
    return q / np.linalg.norm(q) * (1.0 if q[0] >= 0 else -1.0)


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
    extra: dict = field(default_factory=dict)

    @property
    def orientation_wxyz(self) -> np.ndarray:
        """Camera-to-world NED rotation as a unit quaternion (w, x, y, z)."""
        return _as_quat_wxyz(np.asarray(self.view.rotation_nc))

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
        """The AirSim image of `image_type`: uint8 (H, W, 3) for Scene / Segmentation /
        SurfaceNormals / DepthVis (grey replicated), float32 (H, W) for DepthPlanar and
        DepthPerspective (metres). Raises ValueError for unsupported types."""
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


class CameraRig:
    """The cameras of one vessel, rendering one scene.

    Args:
        static_mesh: the static scene geometry (e.g. `Scene.static_mesh()`), world NED.
        objects: the scene objects; `objects[i]` owns the triangles with object_index i (used for
            colours and segmentation names; dynamic meshes may index past the static objects when
            `objects` lists them too).
        cameras: camera configs (default: `default_vessel_cameras()`).
        lighting: sun, sky and fog (default: `Lighting.at(11.0)`).
        origin_n: world point used as float32 origin on the GPU (default: the static mesh centre).
    """

    def __init__(
        self,
        static_mesh: TriangleMesh,
        objects: Sequence[SceneObject],
        cameras: Sequence[CameraConfig] | None = None,
        lighting: Lighting | None = None,
        origin_n: np.ndarray | None = None,
    ) -> None:
        cams = tuple(cameras) if cameras is not None else default_vessel_cameras()
        names = [c.name for c in cams]
        if len(set(names)) != len(names):
            raise ValueError(f"camera names must be unique, got {names}")
        self.cameras = {c.name: c for c in cams}
        self.objects = list(objects)
        self.lighting = lighting or Lighting.at(11.0)
        if origin_n is None:
            v = np.asarray(static_mesh.vertices_n, dtype=float)
            origin_n = np.zeros(3) if len(v) == 0 else 0.5 * (v.min(axis=0) + v.max(axis=0))
            origin_n[2] = 0.0
        self.origin_n = np.asarray(origin_n, dtype=float)
        self._static_mesh = static_mesh
        self._static_ids, self._static_albedo = mesh_ids_albedo(static_mesh, self.objects)
        self._renderers: dict[tuple[int, int], Renderer] = {}

    def config(self, name: str) -> CameraConfig:
        """The config of a camera by name or alias; ValueError listing the cameras if unknown."""
        key = resolve_camera_name(name)
        if key not in self.cameras:
            if name in self.cameras:
                return self.cameras[name]
            raise ValueError(f"unknown camera {name!r}; cameras: {sorted(self.cameras)}")
        return self.cameras[key]

    def set_camera(self, cfg: CameraConfig) -> None:
        """Add or replace a camera (e.g. after simSetCameraPose / simSetCameraFov)."""
        self.cameras[resolve_camera_name(cfg.name)] = cfg

    def _renderer(self, w: int, h: int) -> Renderer:
        key = (w, h)
        if key not in self._renderers:
            r = Renderer(w, h, origin_n=self.origin_n)
            r.set_static(self._static_mesh, self._static_ids, self._static_albedo)
            self._renderers[key] = r
        return self._renderers[key]

    def view(self, name: str, eta_n: np.ndarray, z_n: float = 0.0) -> View:
        """The `View` of a camera on the vessel at eta = (x, y, psi)."""
        cfg = self.config(name)
        pos, rot = camera_pose_n(cfg, eta_n, z_n)
        return View(pos, rot, cfg.width, cfg.height, cfg.fov_rad, cfg.near_m, cfg.far_m)

    def capture(
        self,
        name: str,
        eta_n: np.ndarray,
        time_s: float = 0.0,
        dynamic_mesh: TriangleMesh | None = None,
        image_types: Sequence[int] = (ImageType.SCENE, ImageType.DEPTH_PLANAR, ImageType.SEGMENTATION),
        objects: Sequence[SceneObject] | None = None,
        lighting: Lighting | None = None,
    ) -> CameraData:
        """Render one camera.

        Args:
            name: camera name or alias.
            eta_n: vessel pose (x_n, y_n, psi) in world NED, metres / rad.
            time_s: simulation time, s (stamps the data, animates the waves).
            dynamic_mesh: moving geometry (other vessels, own hull) drawn this frame.
            image_types: AirSim image types wanted (decides which buffers are read back).
            objects: object list for the dynamic mesh's indices (default: the rig's objects).
            lighting: override the rig's lighting for this capture.
        """
        view = self.view(name, eta_n)
        outs = outputs_for(image_types)
        dyn = None
        if dynamic_mesh is not None and len(dynamic_mesh.triangles):
            ids, alb = mesh_ids_albedo(dynamic_mesh, self.objects if objects is None else objects)
            dyn = (dynamic_mesh, ids, alb)
        out: RenderOutput = self._renderer(view.width, view.height).render(
            view, dyn, lighting or self.lighting, time_s, SEG_WATER, SEG_SKY, outs
        )
        return CameraData(
            resolve_camera_name(name), float(time_s), view, out.rgb, out.depth_planar, out.ids, out.normals_n
        )

    def release(self) -> None:
        """Free the GL contexts."""
        for r in self._renderers.values():
            r.release()
        self._renderers.clear()


class CameraSensor:
    """The cameras of one simulated vessel, as a `Simulator` sensor (`sim.attach_sensor(vessel, s)`).

    Reads only the simulator's public API (`scene`, `dynamic_meshes()`, `all_objects()`,
    `vessel_state()`, `vessel_params()`, `air_draft()`). `capture()` renders on demand (what the RPC
    server's simGetImages calls); with `capture_on_update=True` every update also captures all
    cameras into `data` ({camera name: CameraData}).

    Args:
        cameras: camera configs; default the five vessel cameras sized for the vessel (mast
            0.5 m above its air draft), made at the first use.
        name: sensor name.
        update_period_s: seconds between updates (>= 0).
        image_types: image types captured on update.
        lighting: sun, sky and fog (default `Lighting.at(11.0)`).
        capture_on_update: capture on every update (costly) or only on demand.
        width, height, fov_rad: size and FOV of the default cameras (AirSim defaults 256 x 144, 90 deg).
    """

    def __init__(
        self,
        cameras: Sequence[CameraConfig] | None = None,
        *,
        name: str = "cameras",
        update_period_s: float = 0.1,
        image_types: Sequence[int] = (ImageType.SCENE, ImageType.DEPTH_PLANAR, ImageType.SEGMENTATION),
        lighting: Lighting | None = None,
        capture_on_update: bool = False,
        width: int = 256,
        height: int = 144,
        fov_rad: float = math.pi / 2,
    ) -> None:
        if not (isinstance(update_period_s, float | int) and math.isfinite(update_period_s) and update_period_s >= 0):
            raise ValueError(f"update_period_s must be >= 0 s, got {update_period_s!r}")
        outputs_for(image_types)
        self.name = name
        self.update_period_s = float(update_period_s)
        self.image_types = tuple(int(t) for t in image_types)
        self.lighting = lighting or Lighting.at(11.0)
        self.capture_on_update = bool(capture_on_update)
        self._cameras = None if cameras is None else tuple(cameras)
        self._size = (width, height, fov_rad)
        CameraConfig("check", width, height, fov_rad)
        self._rig: CameraRig | None = None
        self._scene = None
        self._data: dict[str, CameraData] | None = None

    @property
    def data(self) -> dict[str, CameraData] | None:
        """The last captures by camera name (only with `capture_on_update`), or None."""
        return self._data

    def reset(self) -> None:
        """Forget the last captures."""
        self._data = None

    def rig(self, sim: object, vessel_name: str) -> CameraRig:
        """The rig for the simulator's current scene (built at the first use, rebuilt on a new scene)."""
        scene = sim.scene  # type: ignore[attr-defined]
        if self._rig is None or scene is not self._scene:
            cams = self._cameras
            if cams is None:
                p = sim.vessel_params(vessel_name)  # type: ignore[attr-defined]
                mast = float(sim.air_draft(vessel_name)) + 0.5  # type: ignore[attr-defined]
                w, h, fov = self._size
                cams = default_vessel_cameras(w, h, fov, float(p.length_m), mast)
            if self._rig is not None:
                cams = tuple(self._rig.cameras.values())
                self._rig.release()
            self._rig = CameraRig(scene.static_mesh(), scene.objects, cams, self.lighting)
            self._scene = scene
        return self._rig

    def capture(
        self, sim: object, vessel_name: str, camera: str, image_types: Sequence[int] | None = None
    ) -> CameraData:
        """Render one camera of the vessel now (other vessels and traffic included)."""
        rig = self.rig(sim, vessel_name)
        st = sim.vessel_state(vessel_name)  # type: ignore[attr-defined]
        return rig.capture(
            camera,
            np.asarray(st.eta_n, dtype=float),
            time_s=float(sim.time_s),  # type: ignore[attr-defined]
            dynamic_mesh=sim.dynamic_meshes(),  # type: ignore[attr-defined]
            image_types=self.image_types if image_types is None else image_types,
            objects=sim.all_objects(),  # type: ignore[attr-defined]
        )

    def update(self, sim: object, vessel_name: str, t: float) -> None:
        """Simulator hook: capture every camera when `capture_on_update`, else nothing."""
        if self.capture_on_update:
            rig = self.rig(sim, vessel_name)
            self._data = {n: self.capture(sim, vessel_name, n) for n in rig.cameras}

    def segmentation_names(self, sim: object) -> list[str]:
        """Object names in segmentation-id order (simListInstanceSegmentationObjects)."""
        return segmentation_names(sim.all_objects())  # type: ignore[attr-defined]
