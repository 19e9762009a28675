"""Plots people would rather look at than read (matplotlib, Agg backend: files, no screen).

Every ``*_figure`` function builds and returns the figure (the tests read it back); the
``plot_*`` functions save it to a file and close it.  Angles are drawn in degrees.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np


def _plt():
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    return plt


def _save(fig, path: str | Path, dpi: int = 110) -> Path:
    plt = _plt()
    path = Path(path)
    fig.savefig(path, dpi=dpi)
    plt.close(fig)
    return path


SURFACES = ("elevator", "aileron", "rudder", "stabilizer", "flap", "elevon_left", "elevon_right")

#: line styles of the control surfaces: each its own colour, dash pattern and width, the
#: first drawn widest, so that two surfaces at the same deflection (elevator and rudder both
#: at -25 deg in a spin entry) stay visible one inside the other
_STYLES = (
    ("C0", "-", 2.8),
    ("C3", "--", 1.9),
    ("C2", "-.", 1.5),
    ("C4", ":", 1.5),
    ("C1", (0, (5, 1, 1, 1, 1, 1)), 1.4),
    ("C5", (0, (1, 1)), 1.2),
    ("C6", (0, (8, 2)), 1.0),
)


def control_style(index: int) -> dict:
    """Matplotlib keywords (color, linestyle, linewidth, zorder) of the index-th control line."""
    color, ls, lw = _STYLES[index % len(_STYLES)]
    return {"color": color, "linestyle": ls, "linewidth": lw, "zorder": 2 + index}


def plot_controls(ax, t, history, names=None) -> list[str]:
    """Draw the control-surface deflections [deg] of ``history`` (SI: rad) on ``ax``, each in
    its own style (:func:`control_style`); returns the names drawn."""
    names = [n for n in (names or SURFACES) if n in history.channels and history.units.get(n, "rad") in ("rad", "deg")]
    for i, name in enumerate(names):
        y = np.asarray(history[name], dtype=float)
        ax.plot(t, y if history.units.get(name) == "deg" else np.degrees(y), label=name, **control_style(i))
    return names


def _throttles(history) -> list[str]:
    """The throttle channels (fractions 0-1): 'throttle', or one per engine."""
    return [n for n in history.channels if n.startswith("throttle") and history.units.get(n, "1") in ("1", "")]


def history_figure(history, title: str = ""):
    """The standard channels of a run in ten panels: speed, altitude, alpha and beta, body
    rates, attitude, heading, control surfaces, throttle (its own panel and axis), load factor
    and the ground track (north against east, equal scales)."""
    plt = _plt()
    h = history
    t = h.t
    fig = plt.figure(figsize=(11, 12.5))
    gs = fig.add_gridspec(5, 2)
    layout = [  # (row, col, label, series); series None: drawn by its own rule below
        (0, 0, "airspeed [m/s]", [("V", 1.0)]),
        (0, 1, "altitude [m]", [("altitude", 1.0)]),
        (1, 0, "alpha, beta [deg]", [("alpha", np.degrees(1)), ("beta", np.degrees(1))]),
        (1, 1, "body rates p, q, r [deg/s]", [("p", np.degrees(1)), ("q", np.degrees(1)), ("r", np.degrees(1))]),
        (2, 0, "attitude phi, theta [deg]", [("phi", np.degrees(1)), ("theta", np.degrees(1))]),
        (2, 1, "heading psi [deg]", [("psi", np.degrees(1))]),
        (3, 0, "control surfaces [deg]", "controls"),
        (3, 1, "throttle [%]", "throttle"),
        (4, 0, "load factor nz [-]", [("nz", 1.0)]),
    ]
    first = None
    axes = {}
    for row, col, label, series in layout:
        ax = fig.add_subplot(gs[row, col], sharex=first)
        first = first or ax
        axes[label] = ax
        if series == "controls":
            if not plot_controls(ax, t, h):
                ax.text(0.5, 0.5, "no control surfaces", ha="center", va="center", transform=ax.transAxes, color="0.5")
        elif series == "throttle":
            names = _throttles(h)
            for i, name in enumerate(names):
                ax.plot(t, 100.0 * np.asarray(h[name]), label=name, **control_style(i))
            ax.set_ylim(-5, 105)
            if not names:
                ax.text(0.5, 0.5, "no throttle", ha="center", va="center", transform=ax.transAxes, color="0.5")
        else:
            for name, k in series:
                if name not in h.channels:
                    continue
                y = np.asarray(h[name]) * k
                if name == "psi":
                    y = np.degrees(np.unwrap(h[name]))  # no jumps at +/-180 deg
                ax.plot(t, y, label=name)
            ax.ticklabel_format(axis="y", useOffset=False)
            lo, hi = ax.get_ylim()
            if hi - lo < 1e-6:  # a constant channel: do not magnify round-off
                mid = 0.5 * (lo + hi)
                ax.set_ylim(mid - 1.0, mid + 1.0)
        ax.set_ylabel(label, fontsize=9)
        ax.grid(True, alpha=0.3)
        if len(ax.get_legend_handles_labels()[0]) > 1 or series in ("controls", "throttle"):
            if ax.get_legend_handles_labels()[0]:
                ax.legend(fontsize=8, loc="best")
        # time labels under the lowest time panel of each column only
        bottom = (row == 4 and col == 0) or (row == 3 and col == 1)
        ax.tick_params(labelbottom=bottom)
        if bottom:
            ax.set_xlabel("time [s]")
    ax = fig.add_subplot(gs[4, 1])
    axes["ground track"] = ax
    if "north" in h.channels and "east" in h.channels:
        e, n = np.asarray(h["east"]), np.asarray(h["north"])
        ax.plot(e, n, "C0-", label="track")
        ax.plot(e[:1], n[:1], "go", ms=6, label="start")
        ax.plot(e[-1:], n[-1:], "rs", ms=6, label="end")
        ax.set_aspect("equal", adjustable="datalim")
        ax.legend(fontsize=8, loc="best")
    ax.set_xlabel("east [m]")
    ax.set_ylabel("north [m]", fontsize=9)
    ax.set_title("ground track", fontsize=9)
    ax.grid(True, alpha=0.3)
    fig.suptitle(title or "flightdyn simulation")
    fig.tight_layout()
    fig._flightdyn_axes = axes  # panels by label, for the tests
    return fig


def plot_history(history, path: str | Path, title: str = "") -> Path:
    """The standard channels of a run (:func:`history_figure`) as a PNG."""
    return _save(history_figure(history, title), path)


# ------------------------------------------------------------------------------ s-plane
_MODE_COLORS = {"short period": "C0", "phugoid": "C1", "Dutch roll": "C2", "roll": "C3", "spiral": "C4"}
#: poles whose modulus is below this fraction of the largest go into the zoomed inset
NEAR_ORIGIN = 0.15


def _damping_lines(ax, r: float) -> None:
    for z in (0.1, 0.3, 0.5, 0.7, 0.9):
        th = np.arccos(z)
        ax.plot([0, -r * z], [0, r * np.sin(th)], ":", color="0.8", lw=0.8)
        ax.plot([0, -r * z], [0, -r * np.sin(th)], ":", color="0.8", lw=0.8)
        ax.annotate(f"zeta={z:g}", (-r * z, r * np.sin(th)), fontsize=7, color="0.5")


def _inset_near_origin(fig, ax, points: np.ndarray, draw) -> object | None:
    """A zoomed inset on the poles within NEAR_ORIGIN of the largest modulus (phugoid, spiral),
    in the corner of ``ax`` with the fewest poles; ``draw(inset)`` plots into it."""
    points = np.asarray(points, dtype=complex).ravel()
    if points.size == 0:
        return None
    rmax = float(np.max(np.abs(points)))
    near = points[np.abs(points) < NEAR_ORIGIN * rmax]
    if near.size == 0 or near.size == points.size or rmax == 0.0:
        return None
    half = max(float(np.max(np.abs(near.real))), float(np.max(np.abs(near.imag))), 1e-3 * rmax) * 1.35
    fig.canvas.draw()
    to_axes = ax.transData + ax.transAxes.inverted()
    frac = to_axes.transform(np.column_stack([points.real, points.imag]))
    corners = {(0.60, 0.58): (0.6, 0.58), (0.04, 0.58): (0.0, 0.58), (0.60, 0.04): (0.6, 0.0), (0.04, 0.04): (0.0, 0.0)}
    # corner with the fewest poles (in the 0.4 x 0.42 box it would cover), and away from the origin
    ox, oy = to_axes.transform((0.0, 0.0))

    def cost(corner):
        x0, y0 = corners[corner]
        inside = np.sum((frac[:, 0] >= x0) & (frac[:, 0] <= x0 + 0.4) & (frac[:, 1] >= y0) & (frac[:, 1] <= y0 + 0.42))
        covers_origin = (x0 <= ox <= x0 + 0.4) and (y0 <= oy <= y0 + 0.42)
        return (inside + (1000 if covers_origin else 0), -abs(y0 + 0.21 - oy))

    where = min(corners, key=cost)
    ins = ax.inset_axes([where[0], where[1], 0.36, 0.38])
    draw(ins)
    ins.set_xlim(-half, half)
    ins.set_ylim(-half, half)
    ins.axvline(0.0, color="k", lw=0.8)
    ins.axhline(0.0, color="k", lw=0.5)
    ins.tick_params(labelsize=7)
    ins.grid(alpha=0.3)
    ins.set_title(f"near the origin (|s| < {NEAR_ORIGIN * rmax:.2g} 1/s)", fontsize=7)
    ax.indicate_inset_zoom(ins, edgecolor="0.4")
    return ins


def poles_figure(analysis, title: str = ""):
    """The poles of a :class:`~flightdyn.analysis.modes.ModalAnalysis` in the s-plane: mode
    names, lines of constant damping ratio, the imaginary axis, and a zoomed inset on the slow
    modes near the origin (phugoid, spiral) that the scale of the fast ones would hide."""
    plt = _plt()
    fig, ax = plt.subplots(figsize=(7.5, 5.5))

    def draw(a, legend=True):
        seen = set()
        for m in analysis.modes:
            lam = m.eigenvalue
            pts = [lam, lam.conjugate()] if m.oscillatory else [lam]
            lab = m.name if (legend and m.name not in seen) else None
            seen.add(m.name)
            a.plot(
                [p.real for p in pts],
                [p.imag for p in pts],
                "x",
                ms=9,
                mew=2,
                color=_MODE_COLORS.get(m.name, "0.3"),
                label=lab,
            )

    draw(ax)
    ev = np.asarray(analysis.eigenvalues, dtype=complex)
    r = max(1e-3, float(np.max(np.abs(ev)))) * 1.1 if len(ev) else 1.0
    _damping_lines(ax, r)
    ax.axvline(0.0, color="k", lw=0.8)
    ax.axhline(0.0, color="k", lw=0.5)
    ax.set_xlabel("real part [1/s]")
    ax.set_ylabel("imaginary part [rad/s]")
    ax.set_title(title or f"poles ({analysis.unstable_poles} unstable, {analysis.oscillatory_poles} oscillatory)")
    ax.legend(loc="upper center", bbox_to_anchor=(0.5, -0.12), ncol=6, fontsize=8, frameon=False)
    ax.grid(alpha=0.3)
    fig.tight_layout()
    fig._flightdyn_inset = _inset_near_origin(fig, ax, ev, lambda a: draw(a, legend=False))
    return fig


def plot_poles(analysis, path: str | Path, title: str = "") -> Path:
    """:func:`poles_figure` saved to ``path`` (PNG or any matplotlib format)."""
    return _save(poles_figure(analysis, title), path, dpi=120)


def root_locus_figure(speeds, analyses, title: str = ""):
    """Poles against airspeed: one marker per pole coloured by the trim speed, a line through
    each named mode's pole (upper half-plane and real axis) from the lowest speed to the
    highest, its direction shown by an arrow, and a zoomed inset on the modes near the origin."""
    plt = _plt()
    from matplotlib import cm, colors

    speeds = np.asarray(speeds, dtype=float)
    norm = colors.Normalize(
        vmin=float(speeds.min()), vmax=float(speeds.max()) if speeds.max() > speeds.min() else float(speeds.min()) + 1.0
    )
    cmap = plt.get_cmap("viridis")
    fig, ax = plt.subplots(figsize=(8, 6))
    tracks: dict[str, list[complex]] = {}
    for V, ma in zip(speeds, analyses):
        count: dict[str, int] = {}
        for m in ma.modes:
            k = count[m.name] = count.get(m.name, 0) + 1
            key = m.name if k == 1 else f"{m.name} {k}"
            lam = complex(m.eigenvalue)
            tracks.setdefault(key, []).append(complex(lam.real, abs(lam.imag)))

    def draw(a, legend=True):
        for key, pts in tracks.items():
            color = _MODE_COLORS.get(key if key in _MODE_COLORS else key.rsplit(" ", 1)[0], "0.4")
            if len(pts) > 1:
                a.plot(
                    [p.real for p in pts],
                    [p.imag for p in pts],
                    "-",
                    color=color,
                    lw=1.0,
                    alpha=0.7,
                    label=key if legend else None,
                )
                if legend:
                    a.annotate(
                        "",
                        xy=(pts[-1].real, pts[-1].imag),
                        xytext=(pts[-2].real, pts[-2].imag),
                        arrowprops={"arrowstyle": "->", "color": color},
                    )
        for V, ma in zip(speeds, analyses):
            ev = np.asarray(ma.eigenvalues, dtype=complex)
            a.scatter(ev.real, ev.imag, c=[cmap(norm(V))] * len(ev), marker="x", s=40, linewidths=1.5, zorder=3)

    draw(ax)
    every = np.concatenate([np.asarray(ma.eigenvalues, dtype=complex) for ma in analyses]) if analyses else np.array([])
    r = max(1e-3, float(np.max(np.abs(every)))) * 1.1 if every.size else 1.0
    _damping_lines(ax, r)
    ax.axvline(0.0, color="k", lw=0.8)
    ax.axhline(0.0, color="k", lw=0.5)
    sm = cm.ScalarMappable(norm=norm, cmap=cmap)
    fig.colorbar(sm, ax=ax, label="airspeed [m/s]")
    ax.set_xlabel("real part [1/s]")
    ax.set_ylabel("imaginary part [rad/s]")
    ax.set_title(title or "poles against airspeed (lines: each mode from the lowest speed to the highest)")
    ax.legend(loc="upper center", bbox_to_anchor=(0.5, -0.12), ncol=6, fontsize=8, frameon=False)
    ax.grid(alpha=0.3)
    fig.tight_layout()
    fig._flightdyn_inset = _inset_near_origin(fig, ax, every, lambda a: draw(a, legend=False))
    return fig


def plot_root_locus(speeds, analyses, path: str | Path, title: str = "") -> Path:
    """:func:`root_locus_figure` saved to ``path``."""
    return _save(root_locus_figure(speeds, analyses, title), path, dpi=120)


# ------------------------------------------------------------------------- vortex lattice
def vlm_sweep_figure(alpha_deg, coefficients: dict, title: str = ""):
    """CL, CD and Cm (or whichever ``coefficients`` holds: name -> values) against alpha [deg],
    one panel each."""
    plt = _plt()
    names = list(coefficients)
    fig, axes = plt.subplots(len(names), 1, figsize=(7, 2.6 * len(names)), sharex=True, squeeze=False)
    for ax, name in zip(axes[:, 0], names):
        y = np.asarray([np.nan if v is None else v for v in coefficients[name]], dtype=float)
        ax.plot(alpha_deg, y, "o-", ms=4)
        ax.set_ylabel(name)
        ax.grid(alpha=0.3)
        ax.axhline(0.0, color="k", lw=0.5)
    axes[-1, 0].set_xlabel("alpha [deg]")
    fig.suptitle(title or "vortex lattice: coefficients against alpha", fontsize=10)
    fig.tight_layout()
    return fig


def plot_vlm_sweep(alpha_deg, coefficients: dict, path: str | Path, title: str = "") -> Path:
    """:func:`vlm_sweep_figure` saved to ``path``."""
    return _save(vlm_sweep_figure(alpha_deg, coefficients, title), path, dpi=120)
