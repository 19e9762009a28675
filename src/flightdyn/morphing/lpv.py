"""The thesis's linear-parameter-varying flight: one linear model per configuration node,
switched as the wings step, with its trim-continuity update.

D. T. Grant, *Modeling and Dynamic Analysis of a Multi-Joint Morphing Aircraft*, M.S. thesis,
University of Florida, 2009, sec. 3.4.4 (Fig. 3-31): each configuration j has its trim
(x0_j, u0_j) and its perturbation model, and a switch from j to k re-references the
perturbation so that the total state is continuous; :func:`fly_lpv` integrates the total
state, x_dot = A_j (x - x0_j) + B_j (u - u0_j), the same law (docs/missions.md, "The
flight").
"""

from __future__ import annotations

import math

import numpy as np

from ..frames import euler_to_quat, quat_to_euler

STATES = ("u", "w", "q", "theta", "altitude", "v", "p", "r", "phi")


def _node_models(nodes):
    out = []
    for n in nodes:
        sub = n.ss.subsystem(list(STATES), list(n.ss.inputs))
        x0 = np.array([sub.x0[i] for i in range(len(STATES))], float)
        out.append((sub.A, sub.B, x0, np.asarray(sub.u0, float), tuple(sub.inputs)))
    return out


def _at(times, vals, t):
    """Value and rate of the piecewise-linear profile at t (held outside; the rate of the
    segment holding t, the later one at a knot)."""
    if t <= times[0] or t >= times[-1]:
        return float(vals[0] if t <= times[0] else vals[-1]), 0.0
    i = int(np.searchsorted(times, t, side="right") - 1)
    slope = (vals[i + 1] - vals[i]) / (times[i + 1] - times[i])
    return float(vals[i] + slope * (t - times[i])), float(slope)


def fly_lpv(des, ctl, m, x_start, start, profile, *, inertia_rates: bool = True, output_rate: float = 100.0):
    """Fly a mission on the node models of its controller (the LPV form).

    * States: the linear model's u, w, q, theta, altitude, v, p, r, phi (body axes, the
      package's :func:`flightdyn.analysis.linearize.linearize` at each node's 2 N trim);
      heading and position follow from the total state by the exact navigation equations
      (the trims of a turn move in heading and position, so their perturbations are not
      small).
    * Inertia rates: the I_dot w term of the moment equation (eqs. 2-35 to 2-41) on the total
      body rates, -I^-1 (dI/dd d_dot) w, with I and dI/dd from the mass model at the
      configuration flown.
    * Controls: the same controller (:class:`flightdyn.controllers.LinearSystem` matrices at
      the node) as the nonlinear flight, clipped at the control limits.
    * Integration: RK4 at the mission's step, the node held over a step (the configuration
      switches between steps, as the thesis's steps are instantaneous).

    Parameters
    ----------
    des : flightdyn.morphing.mission.Design
        The family aircraft.
    ctl : flightdyn.morphing.control.AltitudeController or flightdyn.morphing.control.TurnController
        The controller; its nodes carry the trims and linear models.
    m : flightdyn.morphing.mission.Mission
    x_start : ndarray
        (13,) the start state.
    start : flightdyn.analysis.trim.TrimResult
        The start trim (its controls are the base).
    profile : tuple of ndarray
        The configuration: knot times [s], d [rad].
    inertia_rates : bool, optional
        Keep the inertia-rate term.
    output_rate : float, optional
        [Hz] of the recorded channels.

    Returns
    -------
    t : ndarray
        [s].
    channels : dict
        Name -> array (SI), like the nonlinear history.
    units : dict
    """
    blocks = ctl.blocks() if hasattr(ctl, "blocks") else (ctl.block(),)
    p_t, p_v = (np.asarray(a, float) for a in profile)
    ac = des.aircraft
    models = _node_models(ctl.nodes)
    node_d = np.array([n.d for n in ctl.nodes])
    ctrl_names = tuple(ac.controls)
    umin = np.array([ac.controls[c].min for c in ctrl_names])
    umax = np.array([ac.controls[c].max for c in ctrl_names])
    base = np.array([start.controls[c] for c in ctrl_names])
    idx = {s: i for i, s in enumerate(STATES)}
    # controller blocks: their matrices at every node (step schedule over d)
    prepared = []
    for b in blocks:
        n, mi, p = b.n_states(), len(b.inputs), len(b.controls)
        vecs = (
            np.asarray(b.schedule.gains)
            if b.schedule is not None
            else b.gain_vector(
                b.A, b.B, b.C, b.D, [b.reference[s] for s in b.inputs], [b.bias.get(c, 0.0) for c in b.controls]
            )[None]
        )
        pts = np.asarray(b.schedule.points) if b.schedule is not None else np.zeros(1)
        var = b.schedule.variable if b.schedule is not None else None
        mode = b.schedule.interpolation if b.schedule is not None else "step"
        cj = [ctrl_names.index(c) for c in b.controls]
        prepared.append((n, mi, p, vecs, pts, var, mode, cj, b.inputs))
    nc_tot = sum(pp[0] for pp in prepared)
    mass = ac.mass

    def gains(pp, sig):
        n, mi, p, vecs, pts, var, mode, cj, inputs = pp
        if var is None:
            g = vecs[0]
        else:
            v = sig[var]
            if mode == "step":
                j = int(np.searchsorted(pts, v + 1e-12, side="right") - 1)
                g = vecs[max(j, 0)]
            else:
                g = np.array([np.interp(v, pts, vecs[:, k]) for k in range(vecs.shape[1])])
        oB = n * n
        oC = oB + n * mi
        oD = oC + p * n
        oY = oD + p * mi
        A = g[:oB].reshape(n, n)
        B = g[oB:oC].reshape(n, mi)
        C = g[oC:oD].reshape(p, n)
        D = g[oD:oY].reshape(p, mi)
        yr = g[oY : oY + mi]
        o = oY + mi
        return A, B, C, D, yr, g[o : o + p]

    def node_of(d):
        j = int(np.searchsorted(node_d, d + 1e-9, side="right") - 1)
        return min(max(j, 0), len(node_d) - 1)

    def deriv(t, z):
        x, psi, xc = z[:9], z[9], z[12:]
        d_val, d_rate = _at(p_t, p_v, t)
        j = node_of(d_val)
        A, B, x0, u0, inputs = models[j]
        sig = {s: x[idx[s]] for s in STATES}
        sig["d"] = d_val
        sig["t"] = t
        u = base.copy()
        xcd = np.zeros(nc_tot)
        o = 0
        for pp in prepared:
            Ac, Bc, Cc, Dc, yr, bias = gains(pp, sig)
            n = pp[0]
            y = np.array([sig[s] for s in pp[8]]) - yr
            xi = xc[o : o + n]
            out = (Cc @ xi if n else 0.0) + Dc @ y + bias
            for k, c in enumerate(pp[7]):
                u[c] += out[k]
            if n:
                xcd[o : o + n] = Ac @ xi + Bc @ y
            o += n
        u = np.clip(u, umin, umax)
        du = np.array([u[ctrl_names.index(c)] for c in inputs]) - u0
        xd = A @ (x - x0) + B @ du
        if inertia_rates and d_rate != 0.0:
            s = mass.state(t, {"d": d_val}, {"d": d_rate})
            w = x[[idx["p"], idx["q"], idx["r"]]]
            xd[[idx["p"], idx["q"], idx["r"]]] -= np.linalg.solve(s.inertia, s.inertia_rate @ w)
        # navigation from the total state (Euler angles 3-2-1; body velocities)
        phi, th = x[idx["phi"]], x[idx["theta"]]
        q_, r_ = x[idx["q"]], x[idx["r"]]
        psi_d = (q_ * math.sin(phi) + r_ * math.cos(phi)) / math.cos(th)
        Cq = _dcm(phi, th, psi)
        vn, ve, _vd = Cq.T @ np.array([x[idx["u"]], x[idx["v"]], x[idx["w"]]])
        return np.r_[xd, psi_d, vn, ve, xcd], u

    # the start: the trim's total state
    x = np.zeros(9)
    phi0, th0, psi0 = (float(a) for a in quat_to_euler(x_start[9:13]))
    vals = {
        "u": x_start[3],
        "v": x_start[4],
        "w": x_start[5],
        "p": x_start[6],
        "q": x_start[7],
        "r": x_start[8],
        "phi": phi0,
        "theta": th0,
        "altitude": -x_start[2],
    }
    for s, i in idx.items():
        x[i] = vals[s]
    z = np.r_[x, psi0, x_start[0], x_start[1], np.zeros(nc_tot)]
    dt = m.step
    n_steps = int(round(m.duration / dt))
    every = max(1, int(round(1.0 / (output_rate * dt))))
    T, Z, U = [0.0], [z.copy()], [deriv(0.0, z)[1]]
    t = 0.0
    for k in range(n_steps):
        k1, _ = deriv(t, z)
        k2, _ = deriv(t + 0.5 * dt, z + 0.5 * dt * k1)
        k3, _ = deriv(t + 0.5 * dt, z + 0.5 * dt * k2)
        k4, _ = deriv(t + dt, z + dt * k3)
        z = z + dt / 6.0 * (k1 + 2 * k2 + 2 * k3 + k4)
        t = (k + 1) * dt
        if not np.all(np.isfinite(z)):
            break
        if (k + 1) % every == 0 or k + 1 == n_steps:
            T.append(t)
            Z.append(z.copy())
            U.append(deriv(t, z)[1])
        if z[idx["altitude"]] <= 0.0:
            break
    T, Z, U = np.array(T), np.array(Z), np.array(U)
    ch = {s: Z[:, i] for s, i in idx.items()}
    ch["psi"] = (Z[:, 9] + math.pi) % (2 * math.pi) - math.pi
    ch["north"], ch["east"] = Z[:, 10], Z[:, 11]
    ch["V"] = np.sqrt(ch["u"] ** 2 + ch["v"] ** 2 + ch["w"] ** 2)
    ch["alpha"] = np.arctan2(ch["w"], ch["u"])
    ch["beta"] = np.arcsin(np.clip(ch["v"] / ch["V"], -1, 1))
    for j, c in enumerate(ctrl_names):
        ch[c] = U[:, j]
    ch["d"] = np.interp(T, p_t, p_v)
    units = {k: "rad" for k in ("theta", "phi", "psi", "alpha", "beta", "d", "elevator", "aileron", "rudder")}
    units.update({k: "rad/s" for k in ("p", "q", "r")})
    units.update({k: "m/s" for k in ("u", "v", "w", "V")})
    units.update({k: "m" for k in ("north", "east", "altitude")})
    units["throttle"] = "1"
    return T, ch, units


def _dcm(phi, th, psi):
    from ..frames import quat_to_dcm

    return quat_to_dcm(euler_to_quat(phi, th, psi))
