"""Radar: PSF ellipse geometry (eqs. 11-15 in world scale), range growth of the azimuth smear,
K-distributed clutter (KS test), shadowing, detections, and the original asvsim image."""

from __future__ import annotations

import math

import numpy as np
import pytest
from _sensor_meshes import box
from scipy import stats

from asvsim.sensors.frames import BodyPose
from asvsim.sensors.radar.asvsim_image import normalise_points, simulate_psf
from asvsim.sensors.radar.clutter import (
    clutter_to_noise,
    git_sigma0,
    k_intensity_cdf,
    k_intensity_sf,
    sample_k_intensity,
    upwind_ratio,
    ward_k_shape,
)
from asvsim.sensors.radar.config import C_LIGHT, ClutterCfg, RadarCfg
from asvsim.sensors.radar.psf import pixel_centres_m, render_cartesian
from asvsim.sensors.radar.sensor import Radar, RadarRenderer
from asvsim.sensors.raycast import SceneCaster
from asvsim.world.scene import SceneObject, SemanticClass, TriangleMesh

ALPHA = math.radians(1.8)
TAU = 0.08e-6
QUIET = ClutterCfg(sea_clutter=False, receiver_noise=False)


def _extent_along(img: np.ndarray, m_px: float, point: np.ndarray) -> tuple[float, float]:
    """Largest |offset| of lit pixel centres from `point` along and across its line of sight, metres."""
    u, v = pixel_centres_m(img.shape[0], m_px)
    rr, cc = np.nonzero(img)
    off = np.stack([u[rr], v[cc]], axis=1) - point
    er = point / np.linalg.norm(point)
    return float(np.abs(off @ er).max()), float(np.abs(off @ np.array([-er[1], er[0]])).max())


@pytest.mark.parametrize("bearing", [0.0, 0.7, 2.0, -2.6])
def test_single_point_gives_one_ellipse_with_formula_semi_axes(bearing):
    g, m_px, r = 2048, 1.0, 800.0
    p = r * np.array([math.cos(bearing), math.sin(bearing)])
    img = render_cartesian(p[None], image_size_px=g, metres_per_pixel=m_px, beamwidth_rad=ALPHA, pulse_length_s=TAU)
    a = r * math.tan(ALPHA / 2)  # across range, metres (eq. 12 in world scale)
    b = C_LIGHT * TAU / 4  # along range: half the range resolution
    along, across = _extent_along(img, m_px, p)
    assert across == pytest.approx(a, abs=m_px)
    assert along == pytest.approx(b, abs=m_px)
    # every lit pixel centre satisfies the ellipse inequality, and the area matches pi a b
    assert img.sum() * m_px**2 == pytest.approx(math.pi * a * b, rel=0.08)
    from scipy import ndimage

    assert ndimage.label(img)[1] == 1


def test_paper_beta_sets_the_range_semi_axis():
    p = np.array([[0.0, 1000.0]])
    beta = math.radians(1.0)
    img = render_cartesian(p, image_size_px=1024, metres_per_pixel=2.0, beamwidth_rad=ALPHA, pulse_length_s=TAU,
                           beta_rad=beta)  # fmt: skip
    along, _ = _extent_along(img, 2.0, p[0])
    assert along == pytest.approx(1000 * math.tan(beta / 2), abs=2.0)


def test_azimuth_smear_grows_with_range_on_the_sensor_image():
    cfg = RadarCfg(range_m=5000.0, image_size_px=1024, n_azimuth_bins=4096, clutter=QUIET)
    ren = RadarRenderer(cfg)
    widths = []
    for r in (1000.0, 2000.0, 4000.0):
        p = np.array([r * math.cos(0.4), r * math.sin(0.4)])
        _, img, _ = ren.render(p[None])
        widths.append(_extent_along(img, cfg.metres_per_pixel, p)[1])
    assert widths[0] < widths[1] < widths[2]
    for r, w in zip((1000.0, 2000.0, 4000.0), widths, strict=True):
        assert w == pytest.approx(r * math.tan(ALPHA / 2), abs=2 * cfg.metres_per_pixel)


def test_polar_and_cartesian_renderers_agree_on_a_point():
    cfg = RadarCfg(range_m=2000.0, image_size_px=1000, n_range_bins=1000, n_azimuth_bins=8192, clutter=QUIET)
    p = np.array([[1200.0, -900.0]])
    _, fast, _ = RadarRenderer(cfg).render(p)
    ref = render_cartesian(p, image_size_px=1000, metres_per_pixel=cfg.metres_per_pixel, beamwidth_rad=ALPHA,
                           pulse_length_s=TAU)  # fmt: skip
    inter = np.logical_and(fast > 0, ref > 0).sum()
    union = np.logical_or(fast > 0, ref > 0).sum()
    assert inter / union > 0.6
    assert _extent_along(fast, cfg.metres_per_pixel, p[0])[1] == pytest.approx(
        _extent_along(ref, cfg.metres_per_pixel, p[0])[1], abs=2 * cfg.metres_per_pixel
    )


@pytest.mark.parametrize("shape", [0.3, 1.0, 4.0])
def test_k_sampler_fits_the_k_distribution(shape):
    rng = np.random.default_rng(11)
    x = sample_k_intensity(rng, np.full(20000, 2.5), shape)
    res = stats.kstest(x, lambda z: k_intensity_cdf(z, mean=2.5, shape=shape))
    assert res.pvalue > 0.01
    # and it is not exponential (Rayleigh amplitude) unless the shape is large
    if shape < 1.5:
        assert stats.kstest(x, stats.expon(scale=2.5).cdf).pvalue < 1e-6


def test_k_survival_function_limits():
    # nu -> infinity gives exponential intensity
    z = np.array([0.1, 1.0, 3.0])
    np.testing.assert_allclose(k_intensity_sf(z, mean=1.0, shape=200.0), np.exp(-z), rtol=0.02)
    assert k_intensity_sf(np.array([0.0]), mean=1.0, shape=0.5)[0] == 1.0


def test_clutter_in_the_radar_image_is_k_distributed():
    cl = ClutterCfg(wind_speed_mps=8.0, wind_from_rad=0.0, receiver_noise=False, shape_override=1.5)
    cfg = RadarCfg(range_m=1500.0, image_size_px=256, n_range_bins=150, n_azimuth_bins=4096, clutter=cl,
                   min_range_m=20.0)  # fmt: skip
    ren = RadarRenderer(cfg)
    _, _, power = ren.render(np.zeros((0, 2)), rng=np.random.default_rng(5), antenna_height_m=10.0)
    k = 40
    look = ren.azimuth_centres_rad - cl.wind_from_rad
    mean, _, _ = clutter_to_noise(
        ren.range_centres_m[k], antenna_height_m=10.0, wavelength_m=cfg.wavelength_m, peak_power_w=cfg.peak_power_w,
        pulse_length_s=TAU, beamwidth_rad=ALPHA, vertical_beamwidth_rad=cfg.vertical_beamwidth_rad,
        noise_figure_db=cfg.noise_figure_db, losses_db=cfg.losses_db, wind_speed_mps=8.0, look_from_upwind_rad=look,
    )  # fmt: skip
    unit = power[k] / mean
    assert stats.kstest(unit, lambda z: k_intensity_cdf(z, mean=1.0, shape=1.5)).pvalue > 0.01


def test_clutter_model_trends():
    psi = np.radians([0.1, 0.5, 2.0])
    s = git_sigma0(psi, wavelength_m=0.032, wind_speed_mps=8.0)
    assert np.all(np.diff(s) > 0)  # more clutter at steeper grazing
    assert np.all(git_sigma0(psi, wavelength_m=0.032, wind_speed_mps=12.0) > s)  # and at more wind
    assert np.all(git_sigma0(psi, wavelength_m=0.032, wind_speed_mps=0.0) == 0)
    assert np.all(git_sigma0(psi, wavelength_m=0.032, wind_speed_mps=8.0, look_from_upwind_rad=math.pi) < s)
    look = np.array([0.5, 1.5, 3.0])
    for pol in ("H", "V"):
        full = git_sigma0(psi, wavelength_m=0.032, wind_speed_mps=8.0, look_from_upwind_rad=look, polarisation=pol)
        up = git_sigma0(psi, wavelength_m=0.032, wind_speed_mps=8.0, polarisation=pol)
        np.testing.assert_allclose(full, up * upwind_ratio(psi, look, 0.032), rtol=1e-12)
    nu = ward_k_shape(psi, np.full(3, 1000.0))
    assert np.all(np.diff(nu) > 0)
    assert ward_k_shape(psi, np.full(3, 1000.0), polarisation="V")[0] > nu[0]


def _scene():
    # a solid block 400 m north, a smaller one hidden behind it, one in the open to the east
    meshes = [
        box((400, -30, -12), (420, 30, 3), 0),
        box((600, -5, -8), (610, 5, 3), 1),
        box((-20, 300, -6), (20, 310, 3), 2),
    ]
    objs = [SceneObject(0, "block", SemanticClass.BUILDING), SceneObject(1, "hidden", SemanticClass.VESSEL),
            SceneObject(2, "east", SemanticClass.VESSEL)]  # fmt: skip
    return SceneCaster(TriangleMesh.concatenate(meshes)), objs


def test_shadowing_points_and_clutter():
    caster, objs = _scene()
    cl = ClutterCfg(wind_speed_mps=10.0, receiver_noise=False)
    radar = Radar(RadarCfg(range_m=1000.0, image_size_px=512, clutter=cl), rng=np.random.default_rng(0))
    d = radar.measure(caster, BodyPose.from_eta(np.zeros((1, 3))), objs)
    pts = d.points_n[0]
    assert len(pts) > 0
    assert not np.any((pts[:, 0] > 590) & (np.abs(pts[:, 1]) < 6))  # nothing of the hidden block
    assert np.any(pts[:, 0] < 401)  # the front face of the block
    ren = radar.renderer
    j = 0  # azimuth bin pointing north
    k_block = int(400.0 / (1000.0 / ren.n_range))
    assert np.all(d.echo_power[0, k_block + 2 :, j] == 0)  # no clutter in the shadow
    assert np.any(d.echo_power[0, : k_block - 2, j] > 0)  # clutter in front of it
    jj = ren.n_azimuth // 2  # south: open water, clutter not cut
    assert np.count_nonzero(d.echo_power[0, k_block + 2 : k_block + 40, jj]) > 0


def test_detections_find_the_blocks():
    caster, objs = _scene()
    radar = Radar(RadarCfg(range_m=1000.0, image_size_px=1000, clutter=QUIET, min_detection_area_m2=20.0))
    d = radar.measure(caster, BodyPose.from_eta(np.array([[0.0, 0.0, 0.6]])), objs)
    det = d.detections[0]
    assert len(det) == 2
    i_n, i_e = np.argmax(det.position_n[:, 0]), np.argmax(det.position_n[:, 1])
    assert det.position_n[i_n] == pytest.approx([400.0, 0.0], abs=8.0)
    assert det.bearing_rad[i_e] == pytest.approx(math.pi / 2, abs=0.02)
    assert det.range_m[i_e] == pytest.approx(300.0, abs=8.0)
    # the north block's face is 60 m wide across the line of sight, plus the beam smear
    assert det.extent_m[i_n, 0] == pytest.approx(60.0 + 2 * 400 * math.tan(ALPHA / 2), rel=0.25)
    assert np.all(det.max_intensity == 1.0)


def test_head_up_rotates_the_image_and_keeps_world_detections():
    caster, objs = _scene()
    pose = BodyPose.from_eta(np.array([[0.0, 0.0, math.pi / 2]]))
    up = Radar(RadarCfg(range_m=1000.0, image_size_px=500, clutter=QUIET, orientation="head_up",
                        min_detection_area_m2=20.0)).measure(caster, pose, objs)  # fmt: skip
    north = Radar(RadarCfg(range_m=1000.0, image_size_px=500, clutter=QUIET,
                           min_detection_area_m2=20.0)).measure(caster, pose, objs)  # fmt: skip
    np.testing.assert_allclose(np.rot90(north.image[0], 1), up.image[0], atol=0)  # east is up when heading east
    a = np.sort(up.detections[0].position_n, axis=0)
    b = np.sort(north.detections[0].position_n, axis=0)
    np.testing.assert_allclose(a, b, atol=3.0)


def test_same_seed_same_image_and_rng_required():
    caster, objs = _scene()
    cfg = RadarCfg(range_m=800.0, image_size_px=256)
    pose = BodyPose.from_eta(np.zeros((1, 3)))
    a = Radar(cfg, rng=np.random.default_rng(4)).measure(caster, pose, objs).image
    b = Radar(cfg, rng=np.random.default_rng(4)).measure(caster, pose, objs).image
    np.testing.assert_array_equal(a, b)
    with pytest.raises(ValueError, match="rng"):
        Radar(cfg)


def test_config_validation():
    with pytest.raises(ValueError, match="mode"):
        RadarCfg(mode="fast")
    with pytest.raises(ValueError, match="min_range_m"):
        RadarCfg(range_m=100.0, min_range_m=200.0)
    with pytest.raises(ValueError, match="polarisation"):
        ClutterCfg(polarisation="X")
    assert RadarCfg().update_period_s == pytest.approx(60 / 36)
    assert RadarCfg().range_resolution_m == pytest.approx(12.0, abs=0.01)


def test_asvsim_mode_reproduces_the_original_arithmetic():
    pts = np.array([[0.0, 0.0], [100.0, 50.0], [60.0, 40.0]])
    pix = normalise_points(pts)
    np.testing.assert_array_equal(pix[0], [1, 1])
    np.testing.assert_array_equal(pix[1], [900, 900])
    np.testing.assert_array_equal(pix[2], [round(0.6 * 899) + 1, round(0.8 * 899) + 1])
    psf, dots = simulate_psf(pts[2:3].tolist() + pts[:2].tolist())
    assert psf.shape == dots.shape == (900, 900, 3) and psf.dtype == np.uint8
    np.testing.assert_array_equal(psf[450, 450], [0, 255, 0])  # the green radar mark
    np.testing.assert_array_equal(psf[450, 455], [0, 255, 0])
    # point 2 at (col, row) = pix[2]: distance to (450, 450) sets the half-axes
    cx, cy = pix[2]
    d = np.array([cx - 450, cy - 450])
    r = np.hypot(*d)
    a = max(3, round(r * 0.2 * 900 / 15000))  # along range
    b = max(2, round(r * 0.2 * 900 / 5000))  # across range
    er = d / r
    lit = psf[..., 0] == 255
    ys, xs = np.nonzero(lit)
    near = np.hypot(xs - cx, ys - cy) < 3 * b
    off = np.stack([xs[near] - cx, ys[near] - cy], axis=1)
    assert np.abs(off @ er).max() == pytest.approx(a, abs=1)
    assert np.abs(off @ np.array([-er[1], er[0]])).max() == pytest.approx(b, abs=1)
    assert dots[cy, cx, 0] == 255 and dots[cy + 1, cx, 0] == 255 and dots[cy + 1, cx + 1, 0] == 0


def test_asvsim_mode_sensor_outputs_the_original_images():
    caster, objs = _scene()
    d = Radar(RadarCfg(mode="asvsim", range_m=1000.0)).measure(caster, BodyPose.from_eta(np.zeros((1, 3))), objs)
    assert d.image.shape == (1, 900, 900, 3) and d.lidar_image.shape == (1, 900, 900, 3) and d.ppi is None
    assert (d.image[0, ..., 0] == 255).sum() > 100


def test_cosine_reflectivity_dims_grazing_surfaces():
    # a wall facing the radar (north) and a low flat slab to the south seen at grazing incidence
    wall = box((300, -20, -15), (310, 20, 3), 0)
    slab = box((-400, -200, -3), (-100, 200, 3), 1)  # top at 3 m above the water, antenna at 5 m
    objs = [SceneObject(0, "wall", SemanticClass.QUAY_WALL), SceneObject(1, "land", SemanticClass.LAND)]
    caster = SceneCaster(TriangleMesh.concatenate([wall, slab]))
    pose = BodyPose.from_eta(np.zeros((1, 3)))
    cfg = RadarCfg(range_m=600.0, image_size_px=600, clutter=QUIET, reflectivity="cosine")
    d = Radar(cfg).measure(caster, pose, objs)
    img = d.image[0]
    north, south = img[:300], img[300:]
    assert north.max() == pytest.approx(1.0, abs=0.01)  # head-on wall face: cos = 1
    # the slab's top at grazing incidence: cos = sin(elevation) <= sin(3 deg) -> 1 + 10 log10(0.05) / 40 < 0.7
    lit = south[south > 0]
    assert lit.size > 0 and np.median(lit) < 0.8
    ideal = Radar(RadarCfg(range_m=600.0, image_size_px=600, clutter=QUIET)).measure(caster, pose, objs).image[0]
    np.testing.assert_array_equal(ideal > 0, img > 0)  # same footprint, different intensity
    with pytest.raises(ValueError, match="reflectivity"):
        RadarCfg(reflectivity="mirror")
