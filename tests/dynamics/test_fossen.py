"""Small-vessel dynamics against independent references, analytic cases and invariants."""

from __future__ import annotations

import math

import numpy as np
import pytest
from scipy.optimize import brentq

from asvsim.dynamics import CALM, Disturbances, VesselDynamics, wrap_angle
from asvsim.vessels import get_vessel

# Full-thrust steady surge of reference asvsim-dynamics.md §8.2 (independent re-implementation).
STEADY_SURGE = {"milliampere": 2.5293, "qiuxin": 2.0053, "cybership2": 0.6055}


def settle(dyn: VesselDynamics, thrust, angle, env=CALM, seconds=400.0, dt=0.02, x=None):
    x = dyn.initial_state(1) if x is None else x
    return dyn.step(x, [thrust], [angle], env, dt=dt, nsteps=int(seconds / dt))


@pytest.mark.parametrize("mode", ["paper", "asvsim"])
@pytest.mark.parametrize("name", sorted(STEADY_SURGE))
def test_full_thrust_steady_surge_matches_reference(name: str, mode: str) -> None:
    p = get_vessel(name)
    dyn = VesselDynamics(p, mode=mode)
    K = p.n_thrusters
    x = settle(dyn, [1.0] * K, [0.5] * K)
    assert round(float(x[0, 3]), 4) == STEADY_SURGE[name]
    assert abs(x[0, 4]) < 1e-9 and abs(x[0, 5]) < 1e-9


@pytest.mark.parametrize("name", sorted(STEADY_SURGE))
def test_steady_surge_solves_the_damping_balance(name: str) -> None:
    """d11(u) u = sum F, solved by root finding from the coefficients alone."""
    p = get_vessel(name)
    d = p.damping
    total = sum(t.max_thrust_n for t in p.thrusters)
    u_star = brentq(lambda u: (-d["X_u"] - d["X_uu"] * abs(u) - d["X_uuu"] * u * u) * u - total, 0.0, 20.0)
    x = settle(VesselDynamics(p), [1.0] * p.n_thrusters, [0.5] * p.n_thrusters)
    assert x[0, 3] == pytest.approx(u_star, abs=1e-7)


def test_reference_turning_states() -> None:
    """Steady turns of reference §8.2 (paper and asvsim agree where no quirk is involved)."""
    ma = VesselDynamics(get_vessel("milliampere"))
    nu = settle(ma, [1, 1], [0.55, 0.5])[0, 3:6]
    np.testing.assert_allclose(nu, [1.130, 1.137, -0.2886], atol=2e-3)
    cs = VesselDynamics(get_vessel("cybership2"))
    nu = settle(cs, [1.0], [1.0])[0, 3:6]
    np.testing.assert_allclose(nu, [0.0439, 0.1895, -0.4217], atol=2e-4)


def test_qiuxin_yaw_arm_sign_paper_vs_asvsim() -> None:
    """More thrust on the starboard unit turns to port in paper mode; the original turns to starboard."""
    q_asv = VesselDynamics(get_vessel("qiuxin"), mode="asvsim")
    nu = settle(q_asv, [1.0, 0.5], [0.5, 0.5])[0, 3:6]
    np.testing.assert_allclose(nu, [1.7493, -0.1796, 0.0612], atol=2e-4)
    q_pap = VesselDynamics(get_vessel("qiuxin"))
    nu_p = settle(q_pap, [1.0, 0.5], [0.5, 0.5])[0, 3:6]
    assert nu_p[2] == pytest.approx(-nu[2], abs=1e-9)  # mirror image
    assert nu_p[1] == pytest.approx(-nu[1], abs=1e-9)


def test_current_drift_while_turning_paper_vs_original_bug() -> None:
    """Reference §6.2: thruster 0 at 0.55, full thrust, 0.5 m/s northward current for 300 s."""
    env = Disturbances(current_speed=0.5, current_dir=0.0)
    pap = settle(VesselDynamics(get_vessel("milliampere")), [1, 1], [0.55, 0.5], env, seconds=300, dt=0.01)
    np.testing.assert_allclose(pap[0, :2], [156.0, -13.0], atol=1.5)
    # the corrected model is a small circle drifting 150 m north: the centre lies within ~6 m of (150, 0)
    asv = settle(VesselDynamics(get_vessel("milliampere"), mode="asvsim"), [1, 1], [0.55, 0.5], env, seconds=300,
                 dt=0.003)
    np.testing.assert_allclose(asv[0, :2], [96.0, -124.0], atol=2.0)


@pytest.mark.parametrize("mode", ["paper", "asvsim"])
def test_pure_current_vessel_ends_moving_with_the_current(mode: str) -> None:
    beta = math.radians(90.0)
    env = Disturbances(current_speed=0.5, current_dir=beta)
    dyn = VesselDynamics(get_vessel("milliampere"), mode=mode)
    x = settle(dyn, [0, 0], [0.5, 0.5], env, seconds=600)
    psi, u, v = x[0, 2], x[0, 3], x[0, 4]
    world = [math.cos(psi) * u - math.sin(psi) * v, math.sin(psi) * u + math.cos(psi) * v]
    np.testing.assert_allclose(world, [0.0, 0.5], atol=1e-4)
    expected_heading = {"paper": -37.6, "asvsim": -29.0}[mode]  # reference §8.2 last row
    assert math.degrees(wrap_angle(psi)) == pytest.approx(expected_heading, abs=0.6)


def rotate(xy: np.ndarray, alpha: float) -> np.ndarray:
    c, s = math.cos(alpha), math.sin(alpha)
    return np.stack([c * xy[..., 0] - s * xy[..., 1], s * xy[..., 0] + c * xy[..., 1]], axis=-1)


@pytest.mark.parametrize("name", ["milliampere", "qiuxin", "mariner"])
def test_rotating_the_scenario_rotates_the_trajectory(name: str) -> None:
    p = get_vessel(name)
    dyn = VesselDynamics(p)
    K = p.n_thrusters
    thrust = [0.8] * K
    angle = [0.6] + [0.5] * (K - 1)
    alpha = 1.1
    base = Disturbances(current_speed=0.3, current_dir=0.4, wind_speed=8.0, wind_dir=2.0, wind_force=20.0,
                        wind_force_dir=-1.0)
    rot = Disturbances(current_speed=0.3, current_dir=0.4 + alpha, wind_speed=8.0, wind_dir=2.0 + alpha,
                       wind_force=20.0, wind_force_dir=-1.0 + alpha)
    x0 = dyn.initial_state(1)
    x1 = dyn.initial_state(1, eta_n=[0.0, 0.0, alpha])
    a = dyn.step(x0, [thrust], [angle], base, dt=0.05, nsteps=2000)
    b = dyn.step(x1, [thrust], [angle], rot, dt=0.05, nsteps=2000)
    np.testing.assert_allclose(rotate(a[0, :2], alpha), b[0, :2], atol=1e-6 * max(1.0, np.abs(a[0, :2]).max()))
    assert wrap_angle(b[0, 2] - a[0, 2] - alpha) == pytest.approx(0.0, abs=1e-9)
    np.testing.assert_allclose(a[0, 3:], b[0, 3:], atol=1e-8)


@pytest.mark.parametrize("name", ["milliampere", "cybership2"])
def test_kinetic_energy_never_increases_without_thrust(name: str) -> None:
    p = get_vessel(name)
    dyn = VesselDynamics(p)
    M = p.mass_matrix
    rng = np.random.default_rng(7)
    for nu0 in rng.uniform(-1, 1, size=(6, 3)) * [p.design_speed_mps, p.design_speed_mps / 2, 0.3]:
        x = dyn.initial_state(1, nu_b=nu0)
        energies = []
        for _ in range(400):
            x = dyn.step(x, [[0.0] * p.n_thrusters], [[0.5] * p.n_thrusters], CALM, dt=0.05)
            nu = x[0, 3:6]
            energies.append(0.5 * nu @ M @ nu)
        assert np.all(np.diff(energies) <= 1e-12 * energies[0])


def test_batch_of_identical_vessels_equals_single_run() -> None:
    dyn = VesselDynamics(get_vessel("milliampere"))
    env = Disturbances(current_speed=0.2, current_dir=1.0, wind_speed=5.0, wind_dir=0.3)
    single = dyn.step(dyn.initial_state(1), [[0.7, 0.4]], [[0.6, 0.45]], env, dt=0.02, nsteps=3000)
    batch = dyn.step(dyn.initial_state(9), [[0.7, 0.4]], [[0.6, 0.45]], env, dt=0.02, nsteps=3000)
    assert np.array_equal(batch, np.repeat(single, 9, axis=0))


@pytest.mark.parametrize(("integrator", "order"), [("rk4", 4), ("euler", 1)])
def test_integrator_convergence_order(integrator: str, order: int) -> None:
    dyn = VesselDynamics(get_vessel("milliampere"), integrator=integrator)
    x0 = dyn.initial_state(1, nu_b=[1.0, 0.1, -0.05])  # no sign change of u, v, r: |.| terms stay smooth
    T = 20.0

    def final(dt: float) -> np.ndarray:
        return dyn.step(x0, [[0.9, 0.6]], [[0.6, 0.5]], CALM, dt=dt, nsteps=int(round(T / dt)))[0]

    ref = VesselDynamics(get_vessel("milliampere"), integrator="rk4")
    exact = ref.step(x0, [[0.9, 0.6]], [[0.6, 0.5]], CALM, dt=0.005, nsteps=4000)[0]
    dts = [0.4, 0.2, 0.1] if integrator == "rk4" else [0.1, 0.05, 0.025]
    errors = [np.abs(final(dt) - exact).max() for dt in dts]
    rates = [math.log2(errors[i] / errors[i + 1]) for i in range(2)]
    assert all(abs(r - order) < 0.3 for r in rates), rates


def test_physical_head_wind_drift_speed() -> None:
    """Head wind from the north on a vessel heading north: steady astern drift solves
    d11(u) u = -0.5 rho_a c_x A_F (V_w + u)^2, from the coefficients alone."""
    p = get_vessel("milliampere")
    d, w = p.damping, p.wind
    V = 10.0

    def balance(u: float) -> float:
        return (-d["X_u"] - d["X_uu"] * abs(u) - d["X_uuu"] * u * u) * u + 0.5 * 1.225 * w.c_x * w.frontal_area_m2 * (
            V + u) ** 2

    u_star = brentq(balance, -5.0, 0.0)
    x = settle(VesselDynamics(p), [0, 0], [0.5, 0.5], Disturbances(wind_speed=V, wind_dir=0.0), seconds=600)
    assert x[0, 3] == pytest.approx(u_star, abs=1e-6)
    assert u_star < 0


def test_wind_force_form_paper_vs_asvsim() -> None:
    """100 N along the heading: d11(u) u = 100 N in both modes (reference §8.2); beam force rotates
    correctly in paper mode and is mirrored in asvsim mode."""
    for mode in ("paper", "asvsim"):
        x = settle(VesselDynamics(get_vessel("milliampere"), mode=mode), [0, 0], [0.5, 0.5],
                   Disturbances(wind_force=100.0), seconds=300, dt=0.01)
        assert x[0, 3] == pytest.approx(0.801, abs=1e-3)
    east = Disturbances(wind_force=100.0, wind_force_dir=math.pi / 2)
    for mode, sign in (("paper", 1.0), ("asvsim", -1.0)):
        dyn = VesselDynamics(get_vessel("milliampere"), mode=mode)
        nu_dot = dyn.nu_dot(dyn.initial_state(1), [[0, 0]], [[0.5, 0.5]], east, t=0.0)
        # paper: 100 N to starboard (east when heading north); asvsim: mirrored to port
        assert nu_dot[0, 1] * sign == pytest.approx(100.0 * np.linalg.inv(get_vessel("milliampere").mass_matrix)[1, 1],
                                                    rel=1e-9)
