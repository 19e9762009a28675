"""Figures in the manner of TM-4009 Figs. 28-49 (matplotlib, Agg: files only).

Usage::

    from flightdyn.aero.spin import plots
    plots.plot_configurations(tables, "out/")      # one PNG per build-up: CY, CN, Cn, Cl, Cm vs omega
    plots.plot_static_body(ap, "out/")              # Figs. 29-31: body vs alpha and beta
    plots.plot_shielded_area(ap, "out/")            # Fig. 28: S_s/S_V vs alpha, all tails
"""

from __future__ import annotations

from pathlib import Path

import numpy as np

from .buildup import COEFFS, SpinTables


def _plt():
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    return plt


def plot_configurations(t: SpinTables, out: str | Path, name: str = "") -> list[Path]:
    """One PNG per configuration of ``t``: five panels against omega, a curve per alpha."""
    plt = _plt()
    out = Path(out)
    out.mkdir(parents=True, exist_ok=True)
    paths = []
    for code, co in t.configurations.items():
        fig, axes = plt.subplots(1, 5, figsize=(17, 3.6))
        for ax, c in zip(axes, COEFFS):
            for i, a in enumerate(t.alpha_deg):
                ax.plot(t.omega, co[c][i], marker="o", ms=3, label=f"alpha {a:g} deg")
            ax.set_xlabel("omega = Omega b / 2U")
            ax.set_title(c)
            ax.grid(alpha=0.3)
        axes[0].legend(fontsize=7)
        fig.suptitle(f"{name} {code}, tail {t.tail}: rotary coefficients (TM-4009 strip theory), right spin")
        fig.tight_layout()
        p = out / f"spin_{code}_tail{t.tail}.png"
        fig.savefig(p, dpi=110)
        plt.close(fig)
        paths.append(p)
    return paths


def plot_static_body(ap, out: str | Path) -> Path:
    """Static body: CL, CD, Cm against alpha; CY, Cn against beta at several alpha."""
    from .body import static_coefficients

    plt = _plt()
    out = Path(out)
    out.mkdir(parents=True, exist_ok=True)
    a = np.radians(np.arange(0, 90.1, 2.0))
    st = static_coefficients(ap, a, 0.0)
    fig, axes = plt.subplots(1, 5, figsize=(18, 3.6))
    for ax, c in zip(axes[:3], ("CL", "CD", "Cm")):
        ax.plot(np.degrees(a), st[c])
        ax.set_xlabel("alpha [deg]")
        ax.set_title(f"body {c} (beta = 0)")
        ax.grid(alpha=0.3)
    b = np.radians(np.arange(0, 30.1, 1.0))
    for al in (10, 20, 30, 40, 60, 70, 80, 90):
        sb = static_coefficients(ap, np.radians(al), b)
        axes[3].plot(np.degrees(b), sb["CY"], label=f"{al}")
        axes[4].plot(np.degrees(b), sb["Cn"], label=f"{al}")
    for ax, c in zip(axes[3:], ("CY", "Cn")):
        ax.set_xlabel("beta [deg]")
        ax.set_title(f"body {c}")
        ax.grid(alpha=0.3)
    axes[3].legend(title="alpha", fontsize=7)
    fig.suptitle("Static body (Allen/Jorgensen cross-flow, TM-4009 Figs. 29-31), cg, wing reference")
    fig.tight_layout()
    p = out / "spin_static_body.png"
    fig.savefig(p, dpi=110)
    plt.close(fig)
    return p


def plot_shielded_area(ap, out: str | Path) -> Path:
    from .vtail import shielded_area

    plt = _plt()
    out = Path(out)
    out.mkdir(parents=True, exist_ok=True)
    a = np.radians(np.arange(0, 90.1, 1.0))
    fig, ax = plt.subplots(figsize=(5.5, 4))
    for n in sorted(ap.tails):
        ax.plot(np.degrees(a), shielded_area(ap, ap.tail(n), a) / ap.fin.area, label=f"tail {n}")
    ax.set_xlabel("alpha [deg]")
    ax.set_ylabel("S_s / S_V")
    ax.set_title("Shielded fin area (TM-4009 Fig. 28)")
    ax.grid(alpha=0.3)
    ax.legend()
    fig.tight_layout()
    p = out / "spin_shielded_area.png"
    fig.savefig(p, dpi=110)
    plt.close(fig)
    return p


def plot_spin_entry(res, path: str | Path) -> Path:
    """Spin entry and recovery: alpha, omega, spin rate, airspeed, controls against time."""
    plt = _plt()
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    run = res.histories["run"]
    h = run.history
    t = h.t
    fig, axes = plt.subplots(2, 2, figsize=(11, 7), sharex=True)
    axes[0, 0].plot(t, np.degrees(h["alpha"]), label="alpha")
    axes[0, 0].plot(t, np.degrees(h["beta"]), label="beta")
    for e in res.predicted:
        if e.stable:
            axes[0, 0].axhline(e.alpha_deg, ls="--", c="k", lw=0.8)
    axes[0, 0].set_ylabel("deg")
    axes[0, 0].legend()
    axes[0, 1].plot(t, res.histories["omega"], label="omega = Omega_down b/2V")
    for e in res.predicted:
        if e.stable:
            axes[0, 1].axhline(e.omega, ls="--", c="k", lw=0.8)
    axes[0, 1].legend()
    axes[1, 0].plot(t, h["V"], label="V [m/s]")
    axes[1, 0].plot(t, h["altitude"] / 100.0, label="altitude [100 m]")
    axes[1, 0].legend()
    from ...plots import plot_controls  # each surface its own style: elevator and rudder overlap at -25 deg

    plot_controls(axes[1, 1], t, h, ("elevator", "rudder", "aileron"))
    axes[1, 1].legend()
    axes[1, 1].set_ylabel("controls [deg]")
    for ax in axes[1]:
        ax.set_xlabel("t [s]")
    for ax in axes.ravel():
        ax.grid(alpha=0.3)
    fig.suptitle(f"Model A tail {res.tail}: spin entry with pro-spin controls and recovery (dashed: predicted)")
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)
    return path
