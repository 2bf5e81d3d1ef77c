"""Track plots of the manoeuvring trials (PNG, top-down: east to the right, north up)."""

from __future__ import annotations

from pathlib import Path

import numpy as np

from .common import Track


def plot_tracks(tracks: dict[str, Track], path: str | Path, title: str, metrics: dict | None = None) -> Path:
    """Draw one or more tracks (label -> Track) with heading ticks and write a PNG."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    fig, (ax, ax2) = plt.subplots(1, 2, figsize=(11, 5), gridspec_kw={"width_ratios": [1.3, 1]})
    for label, tr in tracks.items():
        ax.plot(tr.eta[:, 1], tr.eta[:, 0], label=label)
        step = max(1, len(tr.t) // 25)
        e, n, psi = tr.eta[::step, 1], tr.eta[::step, 0], tr.eta[::step, 2]
        span = max(np.ptp(tr.eta[:, 0]), np.ptp(tr.eta[:, 1]), 1e-6)
        ax.quiver(e, n, np.sin(psi), np.cos(psi), angles="xy", scale_units="xy", scale=25 / span, width=0.003,
                  alpha=0.5)
        ax2.plot(tr.t, np.degrees(np.unwrap(tr.eta[:, 2])), label=f"{label} psi [deg]")
        ax2.plot(tr.t, tr.speed * 10, "--", label=f"{label} U x10 [m/s]")
    ax.set_xlabel("east y [m]")
    ax.set_ylabel("north x [m]")
    ax.set_aspect("equal", adjustable="datalim")
    ax.grid(True, alpha=0.3)
    ax.legend(fontsize=8)
    ax2.set_xlabel("t [s]")
    ax2.grid(True, alpha=0.3)
    ax2.legend(fontsize=8)
    if metrics:
        text = "\n".join(f"{k}: {v:.4g}" if isinstance(v, float) else f"{k}: {v}" for k, v in metrics.items())
        ax.text(0.02, 0.98, text, transform=ax.transAxes, va="top", fontsize=7, family="monospace",
                bbox={"facecolor": "white", "alpha": 0.8})
    fig.suptitle(title)
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)
    return path
