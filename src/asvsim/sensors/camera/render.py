"""Headless OpenGL renderer for the cameras: colour, depth, segmentation ids and normals in one pass.

The renderer draws triangle meshes in the world NED frame plus an infinite water plane at z = 0 and a
sky, with moderngl on an EGL context (`backend="egl"`): Mesa's llvmpipe on a CPU-only machine, the
vendor driver on a GPU machine, the same code.

One `render()` call draws one view into a multiple-render-target framebuffer:

- colour (RGB uint8): sky with sun, water with waves, Fresnel sky reflection and sun glint, Lambert
  shaded meshes, distance fog (Koschmieder: contrast falls to 2 % at the visibility distance);
- segmentation id (int32): the id of the mesh triangle seen at the pixel centre, `water_id` for the
  water plane and `sky_id` where the ray hits nothing;
- planar depth (float32, metres): distance along the camera's optical axis (`x` of the camera frame)
  of the surface seen at the pixel centre; `inf` for sky;
- surface normal (float32, world NED, unit): the geometric normal facing the camera; the water's is
  (0, 0, -1) (waves shade the colour only, the geometry stays a flat plane so depth is exact).

The static mesh is culled per view and far objects drawn at a coarser level of detail
(`asvsim.sensors.camera.culling`: what is exact, what the level of detail may change).

Camera frame (AirSim convention): x forward (optical axis), y right, z down. Pixel (row i, col j)
has its centre at image coordinates (u, v) = (j + 0.5, i + 0.5); its ray in the camera frame is
(1, (u - cx) / f, (v - cy) / f) with cx = W / 2, cy = H / 2 and f = (W / 2) / tan(hfov / 2) (square
pixels; the FOV is horizontal, as AirSim's FOV_Degrees). Images are returned top row first.
"""

from __future__ import annotations

import functools
import math
from collections.abc import Iterable, Sequence
from dataclasses import dataclass
from typing import TYPE_CHECKING, Any, cast

import numpy as np

from asvsim.sensors.camera.culling import DrawList, StaticIndex, lod_levels
from asvsim.world.scene import TriangleMesh

if TYPE_CHECKING:
    import moderngl

    from asvsim.world.scene import SceneObject


def _rgb(values: Iterable[float]) -> tuple[float, float, float]:
    """Three channel values as a tuple."""
    r, g, b = values
    return float(r), float(g), float(b)


def _uniform(prog: moderngl.Program, name: str) -> moderngl.Uniform:
    """A program's uniform `name` (every name this module sets is a plain uniform)."""
    return cast("moderngl.Uniform", prog[name])

_MESH_VS = """
#version 330
uniform mat4 u_mvp;
in vec3 in_pos;
in vec3 in_normal;
in int in_id;
in vec3 in_albedo;
out vec3 v_pos;
// Normal, id and albedo are the same at a triangle's three corners (`_soup`): taken from one corner
// (flat), not interpolated, which spares llvmpipe setting up their interpolation per triangle.
flat out vec3 v_normal;
flat out int v_id;
flat out vec3 v_albedo;
void main() {
    v_pos = in_pos;
    v_normal = in_normal;
    v_id = in_id;
    v_albedo = in_albedo;
    gl_Position = u_mvp * vec4(in_pos, 1.0);
}
"""

_COMMON_FS = """
uniform vec3 u_cam;          // camera position, renderer-local NED (world minus origin)
uniform vec3 u_fwd;          // optical axis, NED unit vector
uniform vec3 u_sun;          // unit vector towards the sun, NED
uniform vec3 u_sun_color;
uniform vec3 u_zenith;
uniform vec3 u_horizon;
uniform float u_extinction;  // 1/m, 3.912 / visibility
uniform float u_time;
uniform vec3 u_water_color;

vec3 sky_color(vec3 d) {
    float up = clamp(-d.z, -1.0, 1.0);
    vec3 c = mix(u_horizon, u_zenith, pow(max(up, 0.0), 0.5));
    if (up < 0.0) c = u_horizon * (1.0 + 0.5 * up);
    float s = max(dot(d, u_sun), 0.0);
    c += u_sun_color * (pow(s, 800.0) * 8.0 + pow(s, 12.0) * 0.25);
    return c;
}

vec3 fogged(vec3 c, float dist) {
    return mix(u_horizon, c, exp(-u_extinction * dist));
}

vec3 tonemap(vec3 c) {
    return pow(clamp(c / (1.0 + c * 0.15), 0.0, 1.0), vec3(1.0 / 2.2));
}
"""

_MESH_FS = (
    """
#version 330
"""
    + _COMMON_FS
    + """
uniform float u_ambient;
in vec3 v_pos;
flat in vec3 v_normal;
flat in int v_id;
flat in vec3 v_albedo;
layout(location = 0) out vec4 o_color;
layout(location = 1) out int o_id;
layout(location = 2) out float o_depth;
layout(location = 3) out vec4 o_normal;
void main() {
    vec3 rel = v_pos - u_cam;
    float dist = length(rel);
    vec3 d = rel / max(dist, 1e-6);
    vec3 n = normalize(v_normal);
    if (dot(n, d) > 0.0) n = -n;
    float lambert = max(dot(n, u_sun), 0.0);
    // Sky light: the zenith colour on up-facing surfaces, the (brighter) horizon on walls, half of
    // it on down-facing ones (light reflected off the water).
    float up = -n.z;
    vec3 sky_light = (up >= 0.0) ? mix(u_horizon, u_zenith, up) : u_horizon * (1.0 + 0.5 * up);
    vec3 c = v_albedo * (u_sun_color * lambert + sky_light * u_ambient + 0.02);
    o_color = vec4(tonemap(fogged(c, dist)), 1.0);
    o_id = v_id;
    o_depth = dot(rel, u_fwd);
    o_normal = vec4(n, 0.0);
}
"""
)

_BG_VS = """
#version 330
in vec2 in_xy;
void main() { gl_Position = vec4(in_xy, 0.0, 1.0); }
"""

_BG_FS = (
    """
#version 330
"""
    + _COMMON_FS
    + """
uniform vec3 u_right;
uniform vec3 u_down;
uniform vec4 u_intr;        // f, cx, cy, image height (pixels)
uniform vec2 u_near_far;
uniform int u_water_id;
uniform int u_sky_id;
layout(location = 0) out vec4 o_color;
layout(location = 1) out int o_id;
layout(location = 2) out float o_depth;
layout(location = 3) out vec4 o_normal;

vec3 wave_normal(vec2 p, float dist) {
    // Sum of a few travelling waves (slopes only): directions, wavelengths (m), amplitudes.
    vec2 g = vec2(0.0);
    const int K = 4;
    vec2 dirs[K] = vec2[K](vec2(1.0, 0.3), vec2(-0.4, 1.0), vec2(0.7, -0.8), vec2(0.2, 1.0));
    float lens[K] = float[K](7.0, 3.1, 1.7, 0.9);
    float amps[K] = float[K](0.10, 0.05, 0.025, 0.012);
    for (int k = 0; k < K; ++k) {
        vec2 dk = normalize(dirs[k]);
        float w = 6.2831853 / lens[k];
        float ph = w * dot(dk, p) - sqrt(9.81 * w) * u_time;
        float fade = exp(-dist / (lens[k] * 25.0));  // no aliasing where a pixel spans a wave
        g += dk * (fade * amps[k] * w * cos(ph));
    }
    return normalize(vec3(-g, -1.0));
}

void main() {
    float u = gl_FragCoord.x;
    float v = u_intr.w - gl_FragCoord.y;
    vec3 r = u_fwd + ((u - u_intr.y) / u_intr.x) * u_right + ((v - u_intr.z) / u_intr.x) * u_down;
    vec3 d = normalize(r);
    float t = (abs(r.z) > 1e-9) ? -u_cam.z / r.z : -1.0;  // planar depth of the water hit
    if (t > 0.0) {
        vec3 p = u_cam + t * r;
        float dist = t * length(r);
        vec3 n = wave_normal(p.xy, dist);
        if (u_cam.z > 0.0) n = -n;
        vec3 refl = reflect(d, n);
        if (refl.z > -0.01) refl = normalize(vec3(refl.xy, -0.01));
        float cosi = clamp(-dot(d, n), 0.0, 1.0);
        float fres = 0.02 + 0.98 * pow(1.0 - cosi, 5.0);
        vec3 c = mix(u_water_color * (0.3 + 0.7 * max(-u_sun.z, 0.0)), sky_color(refl), fres);
        c += u_sun_color * pow(max(dot(refl, u_sun), 0.0), 600.0) * 6.0;
        o_color = vec4(tonemap(fogged(c, dist)), 1.0);
        o_id = u_water_id;
        o_depth = t;
        o_normal = vec4(0.0, 0.0, (u_cam.z > 0.0) ? 1.0 : -1.0, 0.0);
        float n_ = u_near_far.x;
        float f_ = u_near_far.y;
        float zn = (f_ + n_) / (f_ - n_) - 2.0 * f_ * n_ / ((f_ - n_) * max(t, n_));
        gl_FragDepth = clamp(0.5 * zn + 0.5, 0.0, 1.0);
    } else {
        o_color = vec4(tonemap(fogged(sky_color(d), 300.0)), 1.0);  // haze: the sky greys in fog
        o_id = u_sky_id;
        o_depth = 1.0 / 0.0;
        o_normal = vec4(0.0);
        gl_FragDepth = 1.0;
    }
}
"""
)


#: Default level-of-detail budget of `Renderer` (pixels): outline errors at most this on screen.
DEFAULT_LOD_PX: float | None = 1.0


#: Static meshes with fewer triangles are drawn whole (choosing chunks would cost more than it saves).
CULL_MIN_TRIANGLES = 4096


class RenderUnavailable(RuntimeError):
    """No OpenGL context could be made on this machine (EGL/Mesa runtime missing)."""


@functools.cache
def egl_available() -> bool:
    """Whether this machine can make a headless EGL OpenGL context (asked once per process)."""
    try:
        import moderngl

        kwargs: dict[str, Any] = {"backend": "egl"}  # as `Renderer` passes it (the stubs type it oddly)
        moderngl.create_standalone_context(**kwargs).release()
    except Exception:  # noqa: BLE001 - moderngl raises plain Exception subclasses (or is not installed)
        return False
    return True


@dataclass(frozen=True)
class Lighting:
    """Sun, sky and fog of a rendered view.

    Attributes:
        sun_dir_n: (3,) unit vector towards the sun, world NED (negative z is above the horizon).
        sun_color: linear RGB irradiance of the sun (about 1 at noon).
        zenith_color: linear RGB of the sky straight up.
        horizon_color: linear RGB of the sky at the horizon.
        water_color: linear RGB of the water body (the colour not reflected).
        visibility_m: meteorological visibility (fog), metres; contrast falls to 2 % there.
        ambient: strength of the sky light on meshes.
    """

    sun_dir_n: tuple[float, float, float] = (-0.433, -0.25, -0.866)
    sun_color: tuple[float, float, float] = (1.0, 0.96, 0.9)
    zenith_color: tuple[float, float, float] = (0.25, 0.45, 0.85)
    horizon_color: tuple[float, float, float] = (0.75, 0.82, 0.9)
    water_color: tuple[float, float, float] = (0.03, 0.12, 0.16)
    visibility_m: float = 8000.0
    ambient: float = 0.6

    @staticmethod
    def at(time_of_day_h: float, visibility_m: float = 8000.0) -> Lighting:
        """Lighting for a local solar time in hours [0, 24) and a visibility in metres.

        The sun rises in the east at 06:00, culminates due south at 12:00 at 60 degrees elevation
        and sets in the west at 18:00. Sky colours redden near sunrise/sunset and darken at night.
        """
        if not 0.0 <= time_of_day_h < 24.0:
            raise ValueError(f"time_of_day_h must be in [0, 24) hours, got {time_of_day_h}")
        if not visibility_m > 0.0:
            raise ValueError(f"visibility_m must be > 0 metres, got {visibility_m}")
        phase = (time_of_day_h - 6.0) / 12.0  # 0 at sunrise, 1 at sunset
        elev = math.radians(60.0) * math.sin(math.pi * phase)
        azim = math.radians(90.0 + 180.0 * phase)  # clockwise from north
        sun = (math.cos(elev) * math.cos(azim), math.cos(elev) * math.sin(azim), -math.sin(elev))
        day = float(np.clip(math.sin(elev) * 4.0 + 0.3, 0.0, 1.0))
        low = float(np.clip(1.0 - abs(math.sin(elev)) * 4.0, 0.0, 1.0)) * (1.0 if elev > -0.2 else 0.0)
        night = (0.01, 0.015, 0.03)
        sun_c = _rgb(day * (a * (1 - low) + b * low) for a, b in zip((1.0, 0.96, 0.9), (1.0, 0.55, 0.3), strict=True))
        zen = _rgb(n + day * (a - n) for a, n in zip((0.25, 0.45, 0.85), night, strict=True))
        hor = _rgb(
            n + day * (a * (1 - low) + b * low - n)
            for a, b, n in zip((0.75, 0.82, 0.9), (0.95, 0.6, 0.4), night, strict=True)
        )
        return Lighting(sun_dir_n=sun, sun_color=sun_c, zenith_color=zen, horizon_color=hor, visibility_m=visibility_m)


@dataclass(frozen=True)
class View:
    """One camera view: pose, resolution and horizontal field of view.

    Attributes:
        position_n: (3,) camera position, world NED, metres.
        rotation_nc: (3, 3) rotation from the camera frame (x forward, y right, z down) to world NED.
        width, height: image size in pixels.
        fov_rad: horizontal field of view, rad, in (0, pi).
        near_m, far_m: clip distances, metres (meshes beyond `far_m` are not drawn; the water plane
            and sky extend to infinity).
    """

    position_n: np.ndarray
    rotation_nc: np.ndarray
    width: int
    height: int
    fov_rad: float
    near_m: float = 0.05
    far_m: float = 20000.0

    @property
    def focal_px(self) -> float:
        """Focal length in pixels (square pixels)."""
        return (self.width / 2.0) / math.tan(self.fov_rad / 2.0)

    def rays_c(self) -> np.ndarray:
        """(H, W, 3) un-normalised pixel-centre rays in the camera frame with x = 1 (planar depth 1)."""
        f = self.focal_px
        u = (np.arange(self.width) + 0.5 - self.width / 2.0) / f
        v = (np.arange(self.height) + 0.5 - self.height / 2.0) / f
        rays = np.empty((self.height, self.width, 3))
        rays[..., 0] = 1.0
        rays[..., 1] = u[None, :]
        rays[..., 2] = v[:, None]
        return rays


@dataclass
class RenderOutput:
    """What one `render()` returns (arrays top row first).

    Attributes:
        rgb: (H, W, 3) uint8 colour image, or None when not requested.
        ids: (H, W) int32 segmentation id per pixel, or None.
        depth_planar: (H, W) float32 planar depth, metres (inf where sky), or None.
        normals_n: (H, W, 3) float32 unit surface normals, world NED (zeros where sky), or None.
    """

    rgb: np.ndarray | None
    ids: np.ndarray | None
    depth_planar: np.ndarray | None
    normals_n: np.ndarray | None


def _face_normals(v: np.ndarray, tri: np.ndarray) -> np.ndarray:
    n = np.cross(v[tri[:, 1]] - v[tri[:, 0]], v[tri[:, 2]] - v[tri[:, 0]])
    length = np.linalg.norm(n, axis=1, keepdims=True)
    return n / np.where(length > 0, length, 1.0)


def _soup(mesh: TriangleMesh, ids: np.ndarray, albedo: np.ndarray, origin: np.ndarray) -> bytes:
    """Interleaved vertex bytes: pos 3f, normal 3f, id 1i, albedo 3f per triangle corner."""
    tri = np.asarray(mesh.triangles, dtype=np.int64)
    v = np.asarray(mesh.vertices_n, dtype=np.float64)
    t = len(tri)
    rec = np.zeros((t, 3), dtype=[("p", "<f4", 3), ("n", "<f4", 3), ("i", "<i4"), ("a", "<f4", 3)])
    rec["p"] = (v[tri] - origin).astype(np.float32)
    rec["n"] = _face_normals(v, tri)[:, None, :].astype(np.float32)
    rec["i"] = np.asarray(ids, dtype=np.int32)[:, None]
    rec["a"] = np.asarray(albedo, dtype=np.float32)[:, None, :]
    return rec.tobytes()


class Renderer:
    """Offscreen renderer of one fixed resolution with a static mesh and per-frame dynamic meshes.

    Args:
        width, height: image size in pixels (1..8192).
        origin_n: (3,) world NED point subtracted from every vertex before it goes to float32 on the
            GPU (keep it near the scene to keep precision); default the origin.
        backend: moderngl context backend; "egl" (headless, default) or None (the platform default).
        cull_back_faces: skip triangles seen from behind (meshes have outward normals), so a camera
            inside a closed solid (its own hull) sees out of it, as a game engine's camera does and
            as the LiDAR's ray caster skips exits; False draws both sides.
        cull: draw only the chunks of the static mesh that can reach the image (view frustum, far
            distance, horizontal caps facing away): the image is the same bit for bit
            (`asvsim.sensors.camera.culling`); False draws every static triangle every frame, as
            does a static mesh of fewer than `cull_min_triangles` triangles (default
            `CULL_MIN_TRIANGLES`).
        lod_px: with `cull`, draw objects the static mesh was given with (`set_static(objects=)`)
            at a coarser level of detail where its outline error projects to at most this many
            pixels, and drop objects whose box projects to at most this many; None: full detail
            only. Changes pixels within that distance of silhouettes (see the culling module).
        cull_min_triangles: static meshes with fewer triangles are drawn whole.

    Attributes:
        last_drawn_triangles: static triangles the last `render` drew.
    """

    def __init__(
        self,
        width: int,
        height: int,
        origin_n: np.ndarray | None = None,
        backend: str | None = "egl",
        cull_back_faces: bool = True,
        cull: bool = True,
        lod_px: float | None = DEFAULT_LOD_PX,
        cull_min_triangles: int = CULL_MIN_TRIANGLES,
    ) -> None:
        import moderngl

        if lod_px is not None and not (isinstance(lod_px, float | int) and math.isfinite(lod_px) and lod_px > 0):
            raise ValueError(f"lod_px must be None or a number of pixels > 0, got {lod_px!r}")
        self.cull = bool(cull)
        if not isinstance(cull_min_triangles, int | np.integer) or cull_min_triangles < 0:
            raise ValueError(f"cull_min_triangles must be an integer >= 0, got {cull_min_triangles!r}")
        self.cull_min_triangles = int(cull_min_triangles)
        self.lod_px = None if lod_px is None else float(lod_px)
        self._index: StaticIndex | None = None
        self._ibo: moderngl.Buffer | None = None
        self._ibo_vao: moderngl.VertexArray | None = None
        self.last_drawn_triangles = 0

        for name, val in (("width", width), ("height", height)):
            if not isinstance(val, int | np.integer) or not 1 <= int(val) <= 8192:
                raise ValueError(f"{name} must be an integer in [1, 8192] pixels, got {val!r}")
        self.width = int(width)
        self.height = int(height)
        self.origin_n = np.zeros(3) if origin_n is None else np.asarray(origin_n, dtype=np.float64)
        self.cull_back_faces = bool(cull_back_faces)
        kwargs: dict[str, Any] = {"backend": backend} if backend else {}
        try:
            self.ctx = moderngl.create_standalone_context(require=330, **kwargs)
        except Exception as exc:  # noqa: BLE001 - moderngl raises plain Exception subclasses
            raise RenderUnavailable(
                f"no OpenGL 3.3 context (backend={backend!r}): {exc}. Headless rendering needs the "
                "EGL/Mesa runtime: apt-get install -y libegl1 libegl-mesa0 libgl1 libgl1-mesa-dri libgbm1"
            ) from exc
        ctx = self.ctx
        self._mesh_prog = ctx.program(vertex_shader=_MESH_VS, fragment_shader=_MESH_FS)
        self._bg_prog = ctx.program(vertex_shader=_BG_VS, fragment_shader=_BG_FS)
        size = (self.width, self.height)
        self._tex_color = ctx.texture(size, 4, dtype="f1")
        self._tex_id = ctx.texture(size, 1, dtype="i4")
        self._tex_depth = ctx.texture(size, 1, dtype="f4")
        self._tex_normal = ctx.texture(size, 4, dtype="f4")
        self._depth_rb = ctx.depth_renderbuffer(size)
        self.fbo = ctx.framebuffer(
            color_attachments=[self._tex_color, self._tex_id, self._tex_depth, self._tex_normal],
            depth_attachment=self._depth_rb,
        )
        # Without the normals target (a quarter of the bytes written per pixel) when not asked for.
        self._fbo3 = ctx.framebuffer(
            color_attachments=[self._tex_color, self._tex_id, self._tex_depth], depth_attachment=self._depth_rb
        )
        quad = np.array([-1.0, -1.0, 3.0, -1.0, -1.0, 3.0], dtype="f4")
        self._bg_vbo = ctx.buffer(quad.tobytes())
        self._bg_vao = ctx.vertex_array(self._bg_prog, [(self._bg_vbo, "2f", "in_xy")])
        self._static: tuple | None = None
        self._dyn_vbo: moderngl.Buffer | None = None
        self._dyn_vao: moderngl.VertexArray | None = None
        self._dyn_capacity = 0

    def release(self) -> None:
        """Free the GL context and its resources."""
        self.ctx.release()

    def __enter__(self) -> Renderer:
        return self

    def __exit__(self, *exc: object) -> None:
        self.release()

    def _vao(self, vbo: moderngl.Buffer) -> moderngl.VertexArray:
        """A vertex array of the mesh program over `vbo` (position, normal, id, albedo per vertex)."""
        return self.ctx.vertex_array(
            self._mesh_prog, [(vbo, "3f 3f 1i 3f", "in_pos", "in_normal", "in_id", "in_albedo")]
        )

    def set_static(
        self,
        mesh: TriangleMesh,
        ids: np.ndarray,
        albedo: np.ndarray,
        objects: Sequence[SceneObject] | None = None,
    ) -> None:
        """Upload the static geometry (drawn every frame until replaced).

        Args:
            mesh: triangles in world NED.
            ids: (T,) int32 segmentation id per triangle.
            albedo: (T, 3) linear RGB in [0, 1] per triangle.
            objects: the objects `mesh.object_index` indexes (`Scene.objects` for
                `Scene.static_mesh()`): their extruded footprints get coarser levels of detail
                (used with `lod_px`); None: no levels of detail.
        """
        with self.ctx:  # this renderer's GL context current (another renderer's may be)
            self._set_static(mesh, ids, albedo, objects)

    def _set_static(
        self, mesh: TriangleMesh, ids: np.ndarray, albedo: np.ndarray, objects: Sequence[SceneObject] | None
    ) -> None:
        for res in (self._ibo_vao, self._ibo):
            if res is not None:
                res.release()
        self._ibo_vao = self._ibo = None
        self._index = None
        if self._static is not None:
            self._static[1].release()
            self._static[0].release()
            self._static = None
        if len(mesh.triangles) == 0:
            return
        ids = np.asarray(ids, dtype=np.int32)
        albedo = np.asarray(albedo, dtype=np.float32).reshape(-1, 3)
        n_base = len(mesh.triangles)
        data = _soup(mesh, ids, albedo, self.origin_n)
        n_all = n_base
        if self.cull and n_base >= self.cull_min_triangles:
            tri = np.asarray(mesh.triangles, dtype=np.int64)
            verts = np.asarray(mesh.vertices_n, dtype=np.float64)
            oi = np.asarray(mesh.object_index, dtype=np.int64)
            level = np.zeros(n_base, dtype=np.int64)
            tolerance = None
            if objects is not None and self.lod_px is not None:
                lod, lod_level, tolerance = lod_levels(mesh, objects)
                if len(lod.mesh.triangles):
                    src = lod.source_triangle
                    data += _soup(lod.mesh, ids[src], albedo[src], self.origin_n)
                    tri = np.concatenate([tri, np.asarray(lod.mesh.triangles, dtype=np.int64) + len(verts)])
                    verts = np.concatenate([verts, np.asarray(lod.mesh.vertices_n, dtype=np.float64)])
                    oi = np.concatenate([oi, np.asarray(lod.mesh.object_index, dtype=np.int64)])
                    level = np.concatenate([level, lod_level])
                    n_all += len(lod.mesh.triangles)
            self._index = StaticIndex(verts, tri, oi, level, tolerance)
        vbo = self.ctx.buffer(data)
        self._static = (vbo, self._vao(vbo), 3 * n_base)
        if self._index is not None:
            self._ibo = self.ctx.buffer(reserve=max(4, 12 * n_all))
            self._ibo_vao = self.ctx.vertex_array(
                self._mesh_prog,
                [(vbo, "3f 3f 1i 3f", "in_pos", "in_normal", "in_id", "in_albedo")],
                index_buffer=self._ibo,
                index_element_size=4,
            )

    def static_draw_list(self, view: View) -> DrawList | None:
        """The static triangles `render(view)` draws (None: every one, culling is off)."""
        if self._index is None:
            return None
        return self._index.select(view, self.cull_back_faces, self.lod_px)

    def _set_uniforms(self, view: View, light: Lighting, time_s: float, water_id: int, sky_id: int) -> None:
        r = np.asarray(view.rotation_nc, dtype=np.float64)
        fwd, right, down = r[:, 0], r[:, 1], r[:, 2]
        cam = np.asarray(view.position_n, dtype=np.float64) - self.origin_n
        f = view.focal_px
        w, h, n, fa = view.width, view.height, view.near_m, view.far_m
        # Eye space (GL): x right, y up, z backwards.
        view_m = np.eye(4)
        view_m[0, :3], view_m[1, :3], view_m[2, :3] = right, -down, -fwd
        view_m[:3, 3] = -view_m[:3, :3] @ cam
        proj = np.zeros((4, 4))
        proj[0, 0] = 2.0 * f / w
        proj[1, 1] = 2.0 * f / h
        proj[2, 2] = -(fa + n) / (fa - n)
        proj[2, 3] = -2.0 * fa * n / (fa - n)
        proj[3, 2] = -1.0
        mvp = proj @ view_m
        common = {
            "u_cam": tuple(cam),
            "u_fwd": tuple(fwd),
            "u_sun": tuple(np.asarray(light.sun_dir_n) / np.linalg.norm(light.sun_dir_n)),
            "u_sun_color": light.sun_color,
            "u_zenith": light.zenith_color,
            "u_horizon": light.horizon_color,
            "u_extinction": 3.912 / light.visibility_m,
            "u_time": float(time_s),
            "u_water_color": light.water_color,
        }
        for prog in (self._mesh_prog, self._bg_prog):
            for k, val in common.items():
                if k in prog:
                    _uniform(prog, k).value = val
        _uniform(self._mesh_prog, "u_mvp").write(mvp.T.astype("f4").tobytes())
        _uniform(self._mesh_prog, "u_ambient").value = light.ambient
        bg = self._bg_prog
        _uniform(bg, "u_right").value = tuple(right)
        _uniform(bg, "u_down").value = tuple(down)
        _uniform(bg, "u_intr").value = (f, w / 2.0, h / 2.0, float(h))
        _uniform(bg, "u_near_far").value = (n, fa)
        _uniform(bg, "u_water_id").value = int(water_id)
        _uniform(bg, "u_sky_id").value = int(sky_id)

    def render(
        self,
        view: View,
        dynamic: tuple[TriangleMesh, np.ndarray, np.ndarray] | None = None,
        light: Lighting | None = None,
        time_s: float = 0.0,
        water_id: int = 1,
        sky_id: int = 0,
        outputs: tuple[str, ...] = ("rgb", "ids", "depth"),
    ) -> RenderOutput:
        """Render one view.

        Args:
            view: camera pose and intrinsics; its width/height must equal the renderer's.
            dynamic: (mesh, ids (T,), albedo (T, 3)) drawn this frame only (vessels), or None.
            light: sun, sky and fog; default `Lighting()`.
            time_s: simulation time, s (animates the waves).
            water_id, sky_id: segmentation ids of the water plane and of the sky.
            outputs: which of "rgb", "ids", "depth", "normals" to read back.

        Returns:
            `RenderOutput` with the requested arrays (others None), top row first.
        """
        with self.ctx:  # this renderer's GL context current (another renderer's may be)
            return self._render(view, dynamic, light, time_s, water_id, sky_id, outputs)

    def _render(
        self,
        view: View,
        dynamic: tuple[TriangleMesh, np.ndarray, np.ndarray] | None,
        light: Lighting | None,
        time_s: float,
        water_id: int,
        sky_id: int,
        outputs: tuple[str, ...],
    ) -> RenderOutput:
        if (view.width, view.height) != (self.width, self.height):
            raise ValueError(
                f"view size {view.width}x{view.height} differs from the renderer's {self.width}x{self.height}"
            )
        bad = set(outputs) - {"rgb", "ids", "depth", "normals"}
        if bad:
            raise ValueError(f"outputs must be among rgb, ids, depth, normals; got {sorted(bad)}")
        import moderngl

        ctx = self.ctx
        light = light or Lighting()
        fbo = self.fbo if "normals" in outputs else self._fbo3
        fbo.use()
        ctx.viewport = (0, 0, self.width, self.height)
        self._set_uniforms(view, light, time_s, water_id, sky_id)
        ctx.enable(moderngl.DEPTH_TEST)
        ctx.disable(moderngl.CULL_FACE)
        ctx.depth_func = "1"
        self._bg_vao.render(moderngl.TRIANGLES, vertices=3)
        ctx.depth_func = "<"
        if self.cull_back_faces:
            # Outward (NED right-hand) winding stays counter-clockwise on screen: the view is a
            # proper rotation, so front faces are GL's default "ccw".
            ctx.front_face = "ccw"
            ctx.cull_face = "back"
            ctx.enable(moderngl.CULL_FACE)
        if self._static is not None:
            if self._index is not None and self._ibo is not None and self._ibo_vao is not None:
                idx = self._index.select(view, self.cull_back_faces, self.lod_px).vertex_indices()
                self.last_drawn_triangles = len(idx) // 3
                if len(idx):
                    self._ibo.write(idx.tobytes())
                    self._ibo_vao.render(moderngl.TRIANGLES, vertices=len(idx))
            else:
                self.last_drawn_triangles = self._static[2] // 3
                self._static[1].render(moderngl.TRIANGLES, vertices=self._static[2])
        if dynamic is not None and len(dynamic[0].triangles):
            data = _soup(dynamic[0], dynamic[1], dynamic[2], self.origin_n)
            if self._dyn_vbo is None or self._dyn_vao is None or len(data) > self._dyn_capacity:
                if self._dyn_vao is not None:
                    self._dyn_vao.release()
                if self._dyn_vbo is not None:
                    self._dyn_vbo.release()
                self._dyn_capacity = max(len(data), 2 * self._dyn_capacity)
                self._dyn_vbo = ctx.buffer(reserve=self._dyn_capacity)
                self._dyn_vao = self._vao(self._dyn_vbo)
            self._dyn_vbo.write(data)
            self._dyn_vao.render(moderngl.TRIANGLES, vertices=3 * len(dynamic[0].triangles))
        h, w = self.height, self.width

        def read(att: int, comps: int, dtype: str, npdt: str) -> np.ndarray:
            raw = fbo.read(components=comps, attachment=att, dtype=dtype)
            return np.frombuffer(raw, dtype=npdt).reshape(h, w, comps)[::-1]

        rgb = np.ascontiguousarray(read(0, 3, "f1", "u1")) if "rgb" in outputs else None
        ids = np.ascontiguousarray(read(1, 1, "i4", "<i4")[..., 0]) if "ids" in outputs else None
        depth = np.ascontiguousarray(read(2, 1, "f4", "<f4")[..., 0]) if "depth" in outputs else None
        normals = np.ascontiguousarray(read(3, 3, "f4", "<f4")) if "normals" in outputs else None
        return RenderOutput(rgb=rgb, ids=ids, depth_planar=depth, normals_n=normals)
