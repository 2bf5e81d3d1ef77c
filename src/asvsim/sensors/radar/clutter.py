"""Sea clutter and receiver noise for the marine radar emulation.

The paper names sea clutter and receiver noise as missing (section III-B). This module adds both
on the PPI grid (one value per range x azimuth cell), as power relative to the mean receiver noise.

Model and sources
-----------------
1. Mean reflectivity sigma0 (m^2/m^2) from the GIT model (Horst, Dyer & Tuley, "Radar sea clutter
   model", Int. IEEE AP/S URSI Symposium, 1978; valid 1-10 GHz, grazing angles below ~10 deg):
   average wave height h_av = 4.52e-3 U^2.5 (U wind speed, m/s, fully developed sea);
   a = (14.4 lambda + 5.5) psi h_av / lambda; A_i = a^4 / (1 + a^4) (interference);
   A_u = exp(0.2 cos(phi) (1 - 2.8 psi) (lambda + 0.015)^-0.4) (phi: look direction relative to
   upwind); q = 1.1 / (lambda + 0.015)^0.4; A_w = (1.94 U / (1 + U / 15.4))^q;
   sigma0_HH = 3.9e-6 lambda psi^0.4 A_i A_u A_w; for VV (f >= 3 GHz)
   sigma0_VV[dB] = sigma0_HH[dB] - 1.05 ln(h_av + 0.015) + 1.09 ln(lambda) + 1.27 ln(psi + 1e-4) + 9.70.
2. Clutter-to-noise ratio from the radar equation, flat Earth, grazing angle psi = asin(h / r):
   CNR = P_t G^2 lambda^2 sigma0 A_c / ((4 pi)^3 r^4 L k T0 B F) with the resolution cell
   A_c = r alpha (c tau / 2) sec(psi), antenna gain G = 4 pi / (alpha beta_el) and B = 1 / tau.
   Optional sensitivity time control multiplies clutter by min(1, (r / r_stc)^4).
3. Amplitude statistics: the compound K-distribution (Ward, "Compound representation of high
   resolution sea clutter", Electronics Letters 17, 1981; Ward, Tough & Watts, "Sea Clutter:
   Scattering, the K Distribution and Radar Performance", IET, 2nd ed. 2013): intensity
   I = tau x with texture tau ~ Gamma(shape nu, mean mu) and speckle x ~ Exp(1); its survival
   function is P(I > z) = 2 / Gamma(nu) (nu z / mu)^(nu / 2) K_nu(2 sqrt(nu z / mu)).
   Shape from Ward et al.'s empirical formula
   log10 nu = (2/3) log10(psi_deg) + (5/8) log10(A_c) - k_pol [- cos(2 theta_sw) / 3],
   k_pol = 1.39 (V), 2.09 (H), clipped to [0.1, 50].
4. Receiver noise: complex Gaussian, i.e. exponential intensity with mean 1 (Rayleigh amplitude).

Not modelled: spatial and temporal correlation of the texture (every cell is independent, every
revolution is a fresh draw), the radar horizon and ducting, rain clutter, multipath.
"""

from __future__ import annotations

import math

import numpy as np
from scipy import special

#: Boltzmann constant times the standard temperature 290 K, W/Hz.
KT0 = 1.380649e-23 * 290.0


def git_sigma0(
    grazing_rad: np.ndarray,
    *,
    wavelength_m: float,
    wind_speed_mps: float,
    look_from_upwind_rad: np.ndarray | float = 0.0,
    polarisation: str = "H",
) -> np.ndarray:
    """GIT mean sea reflectivity sigma0 (linear, m^2/m^2) at grazing angles `grazing_rad`."""
    psi = np.maximum(np.asarray(grazing_rad, dtype=float), 1e-6)
    lam = float(wavelength_m)
    u = float(wind_speed_mps)
    if u <= 0.0:
        return np.zeros_like(psi)
    h_av = 4.52e-3 * u**2.5
    a = (14.4 * lam + 5.5) * psi * h_av / lam
    a_i = a**4 / (1.0 + a**4)
    a_u = np.exp(0.2 * np.cos(look_from_upwind_rad) * (1.0 - 2.8 * psi) * (lam + 0.015) ** -0.4)
    q = 1.1 / (lam + 0.015) ** 0.4
    a_w = (1.94 * u / (1.0 + u / 15.4)) ** q
    s_hh = 3.9e-6 * lam * psi**0.4 * a_i * a_u * a_w
    if polarisation == "H":
        return s_hh
    if polarisation == "V":
        db = (
            10 * np.log10(np.maximum(s_hh, 1e-30))
            - 1.05 * math.log(h_av + 0.015)
            + 1.09 * math.log(lam)
            + 1.27 * np.log(psi + 1e-4)
            + 9.70
        )
        return 10.0 ** (db / 10.0)
    raise ValueError(f"polarisation must be 'H' or 'V', got {polarisation!r}")


def upwind_ratio(grazing_rad: np.ndarray, look_from_upwind_rad: np.ndarray, wavelength_m: float) -> np.ndarray:
    """sigma0(psi, phi) / sigma0(psi, 0) of the GIT model: A_u(phi) / A_u(0) (both polarisations)."""
    psi = np.maximum(np.asarray(grazing_rad, dtype=float), 1e-6)
    return np.exp(0.2 * (np.cos(look_from_upwind_rad) - 1.0) * (1.0 - 2.8 * psi) * (wavelength_m + 0.015) ** -0.4)


def ward_k_shape(
    grazing_rad: np.ndarray,
    cell_area_m2: np.ndarray,
    *,
    polarisation: str = "H",
    swell_aspect_rad: np.ndarray | float | None = None,
) -> np.ndarray:
    """Empirical K-distribution shape nu (Ward, Tough & Watts), clipped to [0.1, 50]."""
    if polarisation not in ("H", "V"):
        raise ValueError(f"polarisation must be 'H' or 'V', got {polarisation!r}")
    k_pol = 2.09 if polarisation == "H" else 1.39
    psi_deg = np.degrees(np.maximum(np.asarray(grazing_rad, float), 1e-6))
    log_nu = (2.0 / 3.0) * np.log10(psi_deg) + 0.625 * np.log10(np.maximum(cell_area_m2, 1e-6)) - k_pol
    if swell_aspect_rad is not None:
        log_nu = log_nu - np.cos(2.0 * np.asarray(swell_aspect_rad, float)) / 3.0
    return np.clip(10.0**log_nu, 0.1, 50.0)


def sample_k_intensity(rng: np.random.Generator, mean: np.ndarray, shape: np.ndarray) -> np.ndarray:
    """K-distributed intensities with the given mean and shape nu (broadcast), compound sampling."""
    mean = np.asarray(mean, dtype=float)
    shape = np.broadcast_to(np.asarray(shape, dtype=float), mean.shape)
    texture = rng.gamma(shape, 1.0 / shape)  # mean 1
    return mean * texture * rng.standard_exponential(mean.shape)


def k_intensity_sf(z: np.ndarray, *, mean: float, shape: float) -> np.ndarray:
    """Survival function P(I > z) of K-distributed intensity (closed form, Bessel K)."""
    z = np.asarray(z, dtype=float)
    x = 2.0 * np.sqrt(shape * np.maximum(z, 0.0) / mean)
    with np.errstate(divide="ignore", invalid="ignore", over="ignore"):
        # in logs: log 2 - log Gamma(nu) + nu log(x / 2) + log K_nu(x), with K_nu(x) = kve(nu, x) e^-x
        log_sf = math.log(2.0) - special.gammaln(shape) + shape * np.log(x / 2.0) + np.log(special.kve(shape, x)) - x
        sf = np.exp(log_sf)
    return np.where(z <= 0, 1.0, np.clip(np.nan_to_num(sf, nan=0.0), 0.0, 1.0))


def k_intensity_cdf(z: np.ndarray, *, mean: float, shape: float) -> np.ndarray:
    """CDF of K-distributed intensity."""
    return 1.0 - k_intensity_sf(z, mean=mean, shape=shape)


def clutter_to_noise(
    range_m: np.ndarray,
    *,
    antenna_height_m: float,
    wavelength_m: float,
    peak_power_w: float,
    pulse_length_s: float,
    beamwidth_rad: float,
    vertical_beamwidth_rad: float,
    noise_figure_db: float,
    losses_db: float,
    wind_speed_mps: float,
    look_from_upwind_rad: np.ndarray | float = 0.0,
    polarisation: str = "H",
) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """(CNR (linear), grazing angle (rad), cell area (m^2)) at ranges `range_m` (broadcast)."""
    r = np.maximum(np.asarray(range_m, dtype=float), 1e-3)
    h = max(float(antenna_height_m), 0.0)
    psi = np.arcsin(np.clip(h / r, 0.0, 1.0))
    cell = r * beamwidth_rad * (2.998e8 * pulse_length_s / 2.0) / np.maximum(np.cos(psi), 1e-6)
    s0 = git_sigma0(
        psi,
        wavelength_m=wavelength_m,
        wind_speed_mps=wind_speed_mps,
        look_from_upwind_rad=look_from_upwind_rad,
        polarisation=polarisation,
    )
    gain = 4.0 * math.pi / (beamwidth_rad * vertical_beamwidth_rad)
    noise = KT0 * (1.0 / pulse_length_s) * 10.0 ** (noise_figure_db / 10.0)
    pc = peak_power_w * gain**2 * wavelength_m**2 * s0 * cell / ((4 * math.pi) ** 3 * r**4 * 10.0 ** (losses_db / 10.0))
    return pc / noise, psi, cell
