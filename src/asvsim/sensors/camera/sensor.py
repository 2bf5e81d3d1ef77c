"""Cameras: the sensor of the camera's config / sensor / data triple, and its renderer rig.

| part | where |
|---|---|
| config | `CameraConfig`, `CaptureCfg`, `ImageType`, `default_vessel_cameras` (`camera_cfg`) |
| sensor | `CameraSensor` (a `Simulator` sensor), `CameraRig` (the renderer of one vessel's cameras) |
| data | `CameraData` (one capture), `CameraCaptures` (a sensor's update), colour map (`camera_data`) |

- `CameraRig`: renders the cameras of one vessel in a scene (static mesh uploaded once, dynamic meshes
  per capture) with `asvsim.sensors.camera_render.Renderer` (moderngl, EGL).
- `CameraSensor`: the cameras of one simulated vessel; `capture()` renders one camera on demand (the
  RPC server's simGetImages), `update` captures all of them when asked to.

Frames: world NED; vessel body x forward, y starboard, z down; camera frame x forward (optical axis),
y right, z down (AirSim); mounts as `camera_cfg` documents. The names of `camera_cfg` and
`camera_data` are importable from here too.
"""

from __future__ import annotations

import hashlib
import math
from collections.abc import Sequence

import numpy as np

from asvsim.sensors.camera.config import (
    CAMERA_ALIASES,
    MAX_IMAGE_SIDE,
    SUPPORTED_IMAGE_TYPES,
    CameraConfig,
    CaptureCfg,
    ImageType,
    default_vessel_cameras,
    resolve_camera_name,
)
from asvsim.sensors.camera.data import (
    ASVSIM_COLOR_LEVELS,
    COLORMAP_SIZE,
    SEG_OBJECT_OFFSET,
    SEG_SKY,
    SEG_WATER,
    CameraCaptures,
    CameraData,
    outputs_for,
    segmentation_colormap,
    segmentation_names,
)
from asvsim.sensors.camera.render import Lighting, Renderer, RenderOutput, View
from asvsim.sensors.frames import rotation_from_euler
from asvsim.world.scene import SceneObject, SemanticClass, TriangleMesh

__all__ = [
    "ASVSIM_COLOR_LEVELS", "CAMERA_ALIASES", "COLORMAP_SIZE", "MAX_IMAGE_SIDE", "SEG_OBJECT_OFFSET", "SEG_SKY",
    "SEG_WATER", "SUPPORTED_IMAGE_TYPES", "CameraCaptures", "CameraConfig", "CameraData", "CameraRig",
    "CameraSensor", "CaptureCfg", "ImageType", "camera_pose_n", "default_vessel_cameras", "mesh_ids_albedo",
    "object_albedo", "outputs_for", "resolve_camera_name", "segmentation_colormap", "segmentation_names",
]  # fmt: skip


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
    """(3,) linear RGB of an object: its own `albedo` if it has one, else its class colour, varied per name.

    The brightness varies by up to +-20 % and each channel by +-5 % per name (stable hash of the
    name).
    """
    if obj is None:
        return np.array(_CLASS_ALBEDO[SemanticClass.VESSEL])
    if obj.albedo is not None:
        return np.clip(np.asarray(obj.albedo, dtype=float), 0.0, 1.0)  # its own colour (chart buoys)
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
    r_nb = rotation_from_euler(0.0, 0.0, psi)
    pos = np.array([x, y, z_n]) + r_nb @ np.asarray(cfg.p_sensor_b, dtype=float)
    return pos, r_nb @ cfg.rotation_bc()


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
            r.set_static(self._static_mesh, self._static_ids, self._static_albedo, objects=self.objects)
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
    cameras into `data` (a `CameraCaptures`: one `CameraData` per camera, by name).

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
        self._data: CameraCaptures | None = None

    @property
    def data(self) -> CameraCaptures | None:
        """The last update's captures (only with `capture_on_update`), or None."""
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
            self._data = CameraCaptures(float(t), tuple(self.capture(sim, vessel_name, n) for n in rig.cameras))

    def release(self) -> None:
        """Free the rig's GL contexts (on the thread that rendered); the next capture builds a new rig."""
        if self._rig is not None:
            self._rig.release()
        self._rig = None
        self._scene = None

    def segmentation_names(self, sim: object) -> list[str]:
        """Object names in segmentation-id order (simListInstanceSegmentationObjects)."""
        return segmentation_names(sim.all_objects())  # type: ignore[attr-defined]
