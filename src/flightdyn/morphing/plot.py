"""Plots of the morphing MAV: its top view at one configuration, and the paths and time
histories of its window missions (PNG, matplotlib Agg)."""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np

from .planform import Planform
from .vehicle import Vehicle


def plot_planform(v: Vehicle, p: Planform, path: str | Path, cg=None) -> Path:
    """Draw the planform of a configuration (``flightdyn geometry --plot``).

    The rigid wing sections (grey), the feather fans (green), the lattice outline (blue),
    spars and joints, fuselage, tail boom and tails, the mean aerodynamic chord and the cg.
    Axes: y across, x aft downward (cm).

    Parameters
    ----------
    v : flightdyn.morphing.vehicle.Vehicle
    p : flightdyn.morphing.planform.Planform
    path : str or pathlib.Path
        The PNG file.
    cg : array_like, optional
        The cg to mark (AVL axes) [m].

    Returns
    -------
    pathlib.Path
        The file written.

    Examples
    --------
    >>> import tempfile
    >>> from pathlib import Path
    >>> from flightdyn.morphing import planform, vehicle
    >>> from flightdyn.morphing.plot import plot_planform
    >>> with tempfile.TemporaryDirectory() as folder:
    ...     out = plot_planform(vehicle(), planform(vehicle(), [0, 0, 0.26, 0.26]), Path(folder) / "mav.png")
    ...     print(out.name, out.stat().st_size > 0)
    mav.png True
    """
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    from matplotlib.patches import Polygon, Rectangle

    cm = 100.0
    fig, ax = plt.subplots(figsize=(9, 7))
    F = v.fuselage
    ax.add_patch(
        Rectangle(
            (-F.width / 2 * cm, F.x_nose * cm),
            F.width * cm,
            F.length * cm,
            facecolor="0.92",
            edgecolor="0.5",
            lw=0.8,
            zorder=0,
            label="fuselage (not in the lattice)",
        )
    )
    H, Vt = v.htail, v.vtail
    ax.add_patch(
        Rectangle(
            (-H.span / 2 * cm, H.x_le * cm),
            H.span * cm,
            H.chord * cm,
            facecolor="none",
            edgecolor="tab:purple",
            lw=1.0,
            label="horizontal tail",
        )
    )
    ax.plot([0, 0], [Vt.x_le * cm, (Vt.x_le + Vt.chord) * cm], color="tab:red", lw=2.5, label="vertical tail")
    ax.plot([0, 0], [F.x_nose * cm + F.length * cm, H.x_le * cm], color="0.4", lw=1.2, ls="--")
    first = {"piece": True, "fan": True}
    for s in (p.right, p.left):
        for name, P in s.pieces.items():
            xy = np.stack([P[:, 1], P[:, 0]], axis=1) * cm
            if "fan" in name:
                ax.add_patch(
                    Polygon(
                        xy,
                        closed=True,
                        facecolor="tab:green",
                        alpha=0.35,
                        edgecolor="tab:green",
                        lw=0.5,
                        label="feather fan" if first["fan"] else None,
                    )
                )
                first["fan"] = False
            elif name != "centre":
                ax.add_patch(
                    Polygon(
                        xy,
                        closed=True,
                        facecolor="0.6",
                        alpha=0.25,
                        edgecolor="0.3",
                        lw=0.6,
                        label="rigid wing sections" if first["piece"] else None,
                    )
                )
                first["piece"] = False
        spar = np.array([[0.0, s.shoulder[1]], s.shoulder, s.elbow, s.tip]) * cm
        ax.plot(spar[:, 1], spar[:, 0], color="k", lw=1.6)
        ax.plot([s.shoulder[1] * cm, s.elbow[1] * cm], [s.shoulder[0] * cm, s.elbow[0] * cm], "ko", ms=4)
    ol = p.outline() * cm
    ax.plot(ol[:, 1], ol[:, 0], color="tab:blue", lw=1.0, label="lattice outline")
    ax.plot(
        [p.mac_y * cm] * 2,
        [p.mac_le_x * cm, (p.mac_le_x + p.chord) * cm],
        color="tab:orange",
        lw=2.5,
        label="mean aerodynamic chord",
    )
    if cg is not None:
        ax.plot([cg[1] * cm], [cg[0] * cm], marker="P", color="tab:red", ms=9, ls="none", label="cg (fixed)")
    deg = [math.degrees(m) for m in p.config]
    ax.set_title(
        f"{v.name}: mu = {deg[0]:g}, {deg[1]:g}, {deg[2]:g}, {deg[3]:g} deg\n"
        f"span {p.span * cm:.2f} cm, area {p.area * 1e4:.1f} cm^2, chord (MAC) {p.chord * cm:.2f} cm"
    )
    ax.set_xlabel("y [cm] (right)")
    ax.set_ylabel("x [cm] (aft)")
    ax.invert_yaxis()
    ax.set_aspect("equal", adjustable="datalim")
    ax.grid(True, alpha=0.3)
    ax.legend(fontsize=7, loc="lower right")
    fig.tight_layout()
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    fig.savefig(path, dpi=130)
    plt.close(fig)
    return path


def _box_edges(b):
    """The 12 edges of a building (north, east, height)."""
    lo, hi = b.lo, b.hi
    c = np.array(
        [
            [lo[0] if i & 1 == 0 else hi[0], lo[1] if i & 2 == 0 else hi[1], lo[2] if i & 4 == 0 else hi[2]]
            for i in range(8)
        ]
    )
    return [(c[i], c[j]) for i in range(8) for j in range(i + 1, 8) if bin(i ^ j).count("1") == 1]


def plot_mission_path(results, path: str | Path) -> Path:
    """Draw the paths of one or more mission flights in X (north), Y (east) and H (height).

    A 3-D view with the buildings and the window, a top view and a side view (the thesis's
    Figs. 3-36, 3-37, 3-42 and 3-46 in kind).

    Parameters
    ----------
    results : sequence of flightdyn.morphing.mission.MissionResult
    path : str or pathlib.Path
        The PNG file.

    Returns
    -------
    pathlib.Path
        The file written.
    """
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    m = results[0].mission
    w = m.window
    fig = plt.figure(figsize=(15, 5.2))
    grid = fig.add_gridspec(1, 3, width_ratios=(1.2, 1.0, 1.0), wspace=0.35)
    ax3 = fig.add_subplot(grid[0], projection="3d")
    axt = fig.add_subplot(grid[1])
    axs = fig.add_subplot(grid[2])
    for b in m.buildings:
        for p0, p1 in _box_edges(b):
            ax3.plot([p0[0], p1[0]], [p0[1], p1[1]], [p0[2], p1[2]], color="0.5", lw=0.8)
        axt.add_patch(
            matplotlib.patches.Rectangle(
                (b.lo[1], b.lo[0]), b.hi[1] - b.lo[1], b.hi[0] - b.lo[0], facecolor="0.85", edgecolor="0.5"
            )
        )
    # the window square in its face
    others = [i for i in range(3) if i != w.axis]
    sq = []
    for s1, s2 in ((-1, -1), (1, -1), (1, 1), (-1, 1), (-1, -1)):
        p = w.centre.copy()
        p[others[0]] += 0.5 * w.size * s1
        p[others[1]] += 0.5 * w.size * s2
        sq.append(p)
    sq = np.array(sq)
    ax3.plot(sq[:, 0], sq[:, 1], sq[:, 2], color="tab:red", lw=2, label="window")
    axt.plot(sq[:, 1], sq[:, 0], color="tab:red", lw=2)
    lateral = w.axis == 1  # side view along the window's normal
    hax = 1 if lateral else 0
    axs.plot(sq[:, hax], sq[:, 2], color="tab:red", lw=2, label="window")
    for r in results:
        lab = f"{r.variant}{' (LPV)' if r.model == 'lpv' else ''}{'' if r.inertia_rates else ', no I_dot'}: {r.outcome.outcome}"
        P = r.position
        ax3.plot(P[:, 0], P[:, 1], P[:, 2], lw=1.2, label=lab)
        axt.plot(P[:, 1], P[:, 0], lw=1.2)
        axs.plot(P[:, hax], P[:, 2], lw=1.2, label=lab)
    ax3.set_xlabel("X north [m]")
    ax3.set_ylabel("Y east [m]")
    ax3.set_zlabel("H [m]")
    axt.set_xlabel("Y east [m]")
    axt.set_ylabel("X north [m]")
    axt.set_aspect("equal", adjustable="datalim")
    axt.set_title("top view")
    axs.set_xlabel(("Y east" if lateral else "X north") + " [m]")
    axs.set_ylabel("H [m]")
    axs.set_title("side view")
    for a in (axt, axs):
        a.grid(True, alpha=0.3)
    axs.legend(fontsize=7)
    fig.suptitle(f"{m.name}: {m.raw.get('description', m.kind)}")
    path = Path(path)
    fig.savefig(path, dpi=120, bbox_inches="tight")
    plt.close(fig)
    return path


#: the history panels of each mission: (channel, label, factor); the thesis's Figs. 3-33 to
#: 3-35 (dive) and 3-42 to 3-45 (turn)
PANELS = {
    "dive": (
        ("altitude", "H [m]", 1.0),
        ("theta", "pitch angle [deg]", 180 / math.pi),
        ("q", "pitch rate [deg/s]", 180 / math.pi),
        ("elevator", "elevator [deg]", 180 / math.pi),
        ("V", "airspeed [m/s]", 1.0),
        ("d", "sweep d [deg]", 180 / math.pi),
    ),
    "turn": (
        ("phi", "roll angle [deg]", 180 / math.pi),
        ("p", "roll rate [deg/s]", 180 / math.pi),
        ("r", "yaw rate [deg/s]", 180 / math.pi),
        ("beta", "sideslip [deg]", 180 / math.pi),
        ("theta", "pitch angle [deg]", 180 / math.pi),
        ("q", "pitch rate [deg/s]", 180 / math.pi),
        ("altitude", "H [m]", 1.0),
        ("d", "sweep d [deg]", 180 / math.pi),
    ),
}


def plot_mission_histories(results, path: str | Path) -> Path:
    """Draw the time histories of the mission flights, one panel per quantity.

    Parameters
    ----------
    results : sequence of flightdyn.morphing.mission.MissionResult
    path : str or pathlib.Path
        The PNG file.

    Returns
    -------
    pathlib.Path
        The file written.
    """
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    panels = PANELS[results[0].mission.kind]
    ncol = 2
    nrow = (len(panels) + 1) // 2
    fig, axes = plt.subplots(nrow, ncol, figsize=(11, 2.4 * nrow), sharex=True)
    for ax, (name, label, f) in zip(axes.ravel(), panels):
        for r in results:
            if name in r.channels:
                ls = "--" if r.model == "lpv" else (":" if not r.inertia_rates else "-")
                ax.plot(
                    r.t,
                    np.asarray(r.channels[name]) * f,
                    ls=ls,
                    lw=1.1,
                    label=f"{r.variant}{' LPV' if r.model == 'lpv' else ''}{'' if r.inertia_rates else ' no I_dot'}",
                )
        ax.set_ylabel(label)
        ax.grid(True, alpha=0.3)
    for ax in axes[-1]:
        ax.set_xlabel("t [s]")
    axes.ravel()[0].legend(fontsize=7)
    fig.tight_layout()
    path = Path(path)
    fig.savefig(path, dpi=120)
    plt.close(fig)
    return path
