"""The morphing MAV's mission controllers, designed on the package's own linear models and
flown as compiled :class:`flightdyn.controllers.LinearSystem` blocks.

D. T. Grant, *Modeling and Dynamic Analysis of a Multi-Joint Morphing Aircraft*, M.S. thesis,
University of Florida, 2009, sec. 3.4.4-3.4.5 (Figs. 3-30, 3-31, 3-39, 3-40) gives the
structure and none of the numbers: the dive's altitude loop around a linear-quadratic
pitch-rate tracker with integral action (:func:`design_altitude`), and the turn's regulator
about the scheduled banked-turn trims (:func:`design_turn`).  Every configuration node is
trimmed on the thesis's constant 2 N; the gains come from
:func:`flightdyn.analysis.control_design.lqr` (python-control) on
:func:`flightdyn.analysis.linearize.linearize` of those trims.  The designs and their
numbers are in docs/missions.md, "The controllers".
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from typing import Sequence

import numpy as np

from ..errors import InputError

#: Bryson's-rule limits of the pitch-rate tracker (largest acceptable values): w [m/s], q [rad/s],
#: the integral of the pitch-rate error [rad], the elevator [rad].  Designed: a 1 m/s vertical-speed
#: perturbation, a 20 deg/s pitch-rate error held for about 0.1 s, and half the +/-15 deg travel.
TRACKER_LIMITS = {"w": 1.0, "q": math.radians(20.0), "integral_q": math.radians(2.0), "elevator": math.radians(7.5)}
#: outer altitude loop: natural frequency [rad/s] and damping of h/h_c with an ideal inner loop
#: (designed: the pitch-rate command of a 10 m step at 22 m/s starts at w_n^2 dh / V = 41 deg/s,
#: inside the +/-40 deg/s axis of the thesis's Fig. 3-34; level again after about 2.5 s)
OUTER_FREQUENCY = 1.25
OUTER_DAMPING = 0.8
#: the pitch term Z [1/s]: the pitch error's share in the pitch-rate command (a 0.5 s attitude lag)
PITCH_GAIN = 2.0
#: the turn's spiral: the slowest closed-loop pole's real part at most this [1/s]
SPIRAL_TARGET = -2.0


@dataclass(frozen=True)
class Node:
    """One configuration of the family, its 2 N trim and linear model.

    Parameters
    ----------
    d : float
        The family variable [rad].
    trim : flightdyn.analysis.trim.TrimResult
    ss : flightdyn.analysis.linearize.StateSpace
        With the position states.
    """

    d: float
    trim: object
    ss: object


def node_trim(ac, d: float, *, altitude: float, thrust: float, bank: float = 0.0):
    """The constant-thrust trim (front side) of a family aircraft, level or in a steady banked turn.

    Parameters
    ----------
    ac : flightdyn.aircraft.Aircraft
        A family aircraft (configuration variable ``d``).
    d : float
        [rad].
    altitude : float
        [m].
    thrust : float
        [N].
    bank : float, optional
        [rad].

    Returns
    -------
    flightdyn.analysis.trim.TrimResult

    Raises
    ------
    flightdyn.errors.TrimError
        If there is no trim between 12 and 40 m/s.
    """
    from ..analysis.trim import trim_constant_thrust
    from ..errors import TrimError

    res = trim_constant_thrust(
        ac, altitude, thrust=thrust, config={"d": float(d)}, bank=float(bank), speed_range=(12.0, 40.0), n_grid=15
    )
    if res.fast is None:
        raise TrimError(
            f"no trim at {thrust:g} N for d = {math.degrees(d):g} deg between 12 and 40 m/s", constraint="thrust"
        )
    return res.fast


def nodes(ac, values: Sequence[float], *, altitude: float, thrust: float, bank_of=None) -> list[Node]:
    """Trim and linearise a family aircraft at each of its configuration nodes.

    Parameters
    ----------
    ac : flightdyn.aircraft.Aircraft
    values : sequence of float
        The nodes d [rad].
    altitude : float
        [m].
    thrust : float
        [N].
    bank_of : callable, optional
        ``bank_of(d)`` [rad]; level by default.

    Returns
    -------
    list of Node
    """
    from ..analysis.linearize import linearize

    out = []
    for d in values:
        tr = node_trim(ac, d, altitude=altitude, thrust=thrust, bank=0.0 if bank_of is None else bank_of(d))
        out.append(Node(float(d), tr, linearize(ac, tr, position=True)))
    return out


# ------------------------------------------------------------------------------ dive
@dataclass(frozen=True)
class TrackerGains:
    """One gain set of the pitch-rate tracker: elevator = -Kw dw - Kq dq - Ki xi + k q_c.

    Parameters
    ----------
    d : float
        The configuration it was designed at [rad].
    speed : float
        Its 2 N trim speed [m/s].
    Kw : float
        [rad per m/s].
    Kq : float
        [rad per rad/s].
    Ki : float
        [rad per rad] (the integral of q_c - q).
    k : float
        The feedforward [rad per rad/s of command].
    eigenvalues : ndarray
        Of the short-period tracker's closed loop (w, q, xi).
    """

    d: float  # the configuration it was designed at [rad]
    speed: float  # its 2 N trim speed [m/s]
    Kw: float  # rad per m/s
    Kq: float  # rad per rad/s
    Ki: float  # rad per rad (integral of q_c - q)
    k: float  # feedforward, rad per rad/s of command
    eigenvalues: np.ndarray  # short-period tracker closed loop (w, q, xi)

    def to_dict(self) -> dict:
        """The gains as JSON writes them (the configuration in degrees)."""
        return {
            "config_deg": math.degrees(self.d),
            "speed": self.speed,
            "Kw": self.Kw,
            "Kq": self.Kq,
            "Ki": self.Ki,
            "k": self.k,
            "eigenvalues": [[float(z.real), float(z.imag)] for z in self.eigenvalues],
        }


def tracker(node: Node, limits=None) -> TrackerGains:
    """LQR pitch-rate tracker with integral action on the short-period model of ``node``.

    The design model is the (w, q) block of the linear model with the elevator (the thesis
    designs on the short period to keep away from the phugoid's poles and zeros); weights by
    Bryson's rule from ``limits`` (:data:`TRACKER_LIMITS`).  The feedforward makes the
    short-period loop without the integrator follow a constant command exactly:
    k = -1 / (c (A - b K_x)^-1 b), c selecting q (Franklin, Powell and Emami-Naeini, *Feedback
    Control of Dynamic Systems*, sec. 7.9, the reference input gain).

    Parameters
    ----------
    node : Node
    limits : dict, optional
        Limits that replace those of :data:`TRACKER_LIMITS`.

    Returns
    -------
    TrackerGains
    """
    from ..analysis.control_design import bryson, lqr

    lim = dict(TRACKER_LIMITS, **(limits or {}))
    w = bryson(lim)
    des = lqr(
        node.ss,
        {k: w[k] for k in ("w", "q", "integral_q")},
        {"elevator": w["elevator"]},
        states=["w", "q"],
        inputs=["elevator"],
        integrators=[{"measure": "q"}],
    )
    Kw, Kq, Ki = (float(x) for x in des.K[0])
    sub = node.ss.subsystem(["w", "q"], ["elevator"])
    Acl = sub.A - sub.B @ des.K[:, :2]
    c = np.array([0.0, 1.0])
    k = float(-1.0 / (c @ np.linalg.solve(Acl, sub.B[:, 0])))
    return TrackerGains(node.d, float(node.trim.speed), Kw, Kq, Ki, k, np.asarray(des.closed_loop_eigenvalues))


@dataclass(frozen=True)
class AltitudeController:
    """The altitude controller over the configuration nodes (Fig. 3-30 of the thesis).

    The dive's, and in the turn the pitch channel that holds the altitude.  Inner loop: the
    pitch-rate tracker (:func:`tracker`).  Outer loop: the altitude error through the filter
    F = k_filter / (tau s + 1) is a pitch command, whose derivative is the pitch-rate command,
    plus the pitch term, q_c = d(theta_c)/dt + Z (theta_c - theta).  Two gain sets, switched
    with the configuration; the trim values (w, theta, elevator) follow the configuration
    (Fig. 3-31, the thesis's trim logic).

    Parameters
    ----------
    nodes : tuple of Node
    nominal, swept : TrackerGains
        A node with d below ``switch`` flies the nominal set, the others the swept one.
    switch : float
        [rad].
    k_filter : float
        [rad/m].
    tau : float
        [s].
    Z : float
        The pitch term [1/s].
    altitude_command : float
        [m].
    start : flightdyn.analysis.trim.TrimResult, optional
        The trim the flight starts from (its controls are the base).
    eigenvalues : dict, optional
        Per node d [deg]: the closed-loop eigenvalues.
    """

    nodes: tuple[Node, ...]
    nominal: TrackerGains
    swept: TrackerGains
    switch: float
    k_filter: float
    tau: float
    Z: float
    altitude_command: float
    start: object = None  # the trim the flight starts from (its controls are the base)
    eigenvalues: dict = field(default_factory=dict)  # per node d [deg]: closed-loop eigenvalues

    def gains_at(self, d: float) -> TrackerGains:
        """The gain set flown at the configuration ``d`` [rad]."""
        return self.swept if d >= self.switch - 1e-12 else self.nominal

    def system(self, node: Node) -> tuple:
        """The controller at a node as a linear system.

        Parameters
        ----------
        node : Node

        Returns
        -------
        tuple
            ``(A, B, C, D, y_ref, u_bias)``: states (theta_c, xi), inputs (altitude, w, q,
            theta), output elevator.
        """
        g = self.gains_at(node.d)
        kF, tau, Z = self.k_filter, self.tau, self.Z
        A = np.array([[-1.0 / tau, 0.0], [-1.0 / tau + Z, 0.0]])
        B = np.array([[-kF / tau, 0.0, 0.0, 0.0], [-kF / tau, 0.0, -1.0, -Z]])
        C = np.array([[g.k * (-1.0 / tau + Z), -g.Ki]])
        D = np.array([[-g.k * kF / tau, -g.Kw, -g.Kq, -g.k * Z]])
        x0 = node.trim.state
        y_ref = [self.altitude_command, float(x0[5]), float(x0[7]), float(node.trim.theta)]
        base = self.start.controls["elevator"] if self.start is not None else node.trim.controls["elevator"]
        bias = [float(node.trim.controls["elevator"] - base)]
        return A, B, C, D, y_ref, bias

    def block(self):
        """The controller as one compiled block, switched over the configuration variable d.

        Returns
        -------
        flightdyn.controllers.LinearSystem
        """
        from ..controllers import LinearSystem

        return LinearSystem.scheduled(
            "d",
            [n.d for n in self.nodes],
            [self.system(n) for n in self.nodes],
            inputs=("altitude", "w", "q", "theta"),
            controls=("elevator",),
            interpolation="step",
            state_names=("theta_command", "integral_q"),
            name="altitude",
        )

    def to_dict(self) -> dict:
        """The controller as JSON writes it: the gain sets, the switch, the filter and the closed loops."""
        return {
            "nominal": self.nominal.to_dict(),
            "swept": self.swept.to_dict(),
            "switch_deg": math.degrees(self.switch),
            "filter_gain": self.k_filter,
            "filter_tau": self.tau,
            "Z": self.Z,
            "altitude_command": self.altitude_command,
            "closed_loop_max_real": {k: float(np.max(v.real)) for k, v in self.eigenvalues.items()},
        }


def closed_loop(node: Node, system, inputs: Sequence[str], controls: Sequence[str], states: Sequence[str]):
    """The eigenvalues of a node's linear model with a controller closed around it.

    Parameters
    ----------
    node : Node
    system : tuple
        ``(A, B, C, D, y_ref, u_bias)`` of the controller.
    inputs : sequence of str
        Its inputs, taken from the states.
    controls : sequence of str
        Its outputs.
    states : sequence of str
        The model's states kept.

    Returns
    -------
    ndarray
    """
    sub = node.ss.subsystem(list(states), list(controls))
    Ac, Bc, Cc, Dc = (np.atleast_2d(np.asarray(m, float)) for m in system[:4])
    n, nc = len(states), Ac.shape[0] if np.asarray(system[0]).size else 0
    Cy = np.zeros((len(inputs), n))
    for i, s in enumerate(inputs):
        Cy[i, list(states).index(s)] = 1.0
    Dc = Dc.reshape(len(controls), len(inputs))
    top = np.hstack([sub.A + sub.B @ Dc @ Cy, sub.B @ Cc.reshape(len(controls), nc)]) if nc else sub.A + sub.B @ Dc @ Cy
    if not nc:
        return np.linalg.eigvals(top)
    bottom = np.hstack([Bc.reshape(nc, len(inputs)) @ Cy, Ac.reshape(nc, nc)])
    return np.linalg.eigvals(np.vstack([top, bottom]))


def design_altitude(
    ac,
    node_values: Sequence[float],
    *,
    altitude: float,
    altitude_command: float,
    thrust: float,
    nominal: float,
    swept: float,
    switch: float | None = None,
    start=None,
    bank_of=None,
) -> AltitudeController:
    """Design the altitude controller of a family aircraft.

    Trim every node, design the nominal and swept trackers and the outer loop (natural
    frequency :data:`OUTER_FREQUENCY`, damping :data:`OUTER_DAMPING` with an ideal inner
    loop), and check that every node's closed loop (longitudinal states) is stable.

    Parameters
    ----------
    ac : flightdyn.aircraft.Aircraft
        A family aircraft.
    node_values : sequence of float
        The nodes d [rad].
    altitude : float
        The trims' altitude [m].
    altitude_command : float
        [m].
    thrust : float
        [N].
    nominal, swept : float
        The nodes the two gain sets are designed at [rad].
    switch : float, optional
        Where the gain sets switch [rad]; half-way by default.
    start : flightdyn.analysis.trim.TrimResult, optional
        The flight's start.
    bank_of : callable, optional
        ``bank_of(d)`` [rad]: banked trims (the turn's pitch channel).

    Returns
    -------
    AltitudeController

    Raises
    ------
    flightdyn.errors.InputError
        If a node's closed loop is not stable.
    """
    values = sorted(set(float(v) for v in list(node_values) + [nominal, swept]))
    ns = nodes(ac, values, altitude=altitude, thrust=thrust, bank_of=bank_of)
    by_d = {n.d: n for n in ns}
    g_nom, g_sw = tracker(by_d[float(nominal)]), tracker(by_d[float(swept)])
    # outer loop with an ideal inner loop (q = q_c, gamma ~ theta): h_dot = V theta_c,
    # theta_c = kF (h_c - h) / (tau s + 1)  ->  tau s^2 + s + V kF = 0
    V = float(by_d[float(nominal)].trim.speed)
    tau = 1.0 / (2.0 * OUTER_DAMPING * OUTER_FREQUENCY)
    kF = OUTER_FREQUENCY**2 * tau / V
    ctl = AltitudeController(
        tuple(ns),
        g_nom,
        g_sw,
        float(0.5 * (nominal + swept) if switch is None else switch),
        kF,
        tau,
        PITCH_GAIN,
        float(altitude_command),
        start,
    )
    eig = {}
    for n in ns:
        lam = closed_loop(
            n, ctl.system(n), ("altitude", "w", "q", "theta"), ("elevator",), ("u", "w", "q", "theta", "altitude")
        )
        eig[round(math.degrees(n.d), 6)] = lam
        if np.max(lam.real) >= 0:
            raise InputError(
                field="controller",
                value=f"d = {math.degrees(n.d):g} deg",
                expected=f"a stable closed loop (pole at {lam[np.argmax(lam.real)]:.3g} 1/s)",
            )
    object.__setattr__(ctl, "eigenvalues", eig)
    return ctl


# ------------------------------------------------------------------------------ turn
#: states and controls of the turn regulator, and their Bryson's-rule limits (designed)
TURN_STATES = ("u", "w", "q", "theta", "v", "p", "r", "phi")
TURN_CONTROLS = ("elevator", "aileron", "rudder")
TURN_LIMITS = {
    "u": 2.0,
    "w": 1.0,
    "q": math.radians(30.0),
    "theta": math.radians(10.0),
    "v": 1.0,
    "p": math.radians(60.0),
    "r": math.radians(30.0),
    "phi": math.radians(10.0),
    "elevator": math.radians(3.0),
    "aileron": math.radians(3.0),
    "rudder": math.radians(3.0),
}


@dataclass(frozen=True)
class TurnController:
    """The turn's regulator about the scheduled banked-turn trims (Figs. 3-39, 3-40 of the
    thesis): at each configuration node, u = u_trim(d) - K(d) (x - x_trim(d)) over
    :data:`TURN_STATES` and :data:`TURN_CONTROLS`, K(d) from LQR on that node's linear model,
    switched with the configuration.

    The thesis holds off the spiral with one proportional gain and flies the rest open loop on
    its linear perturbation model, whose trim re-referencing puts the airplane on the new
    banked trim at once.  The nonlinear airplane must roll into the bank: given the banked
    trim's controls in level flight it rolls the other way (the trim aileron balances the
    turn's yaw-rate roll, which is not there yet) and reaches the ground within 5 s, with the
    proportional bank feedback alone as with the spiral gain.  A full-state regulator about the
    same trims flies the transition; :attr:`spiral` keeps the thesis's measure, the open-loop
    spiral-like pole of each node and its value in closed loop.

    Parameters
    ----------
    nodes : tuple of Node
    gains : tuple of ndarray
        K at each node.
    spiral : dict
        Per node d [deg]: (open-loop, closed-loop) spiral-like pole [1/s].
    start : flightdyn.analysis.trim.TrimResult, optional
        The trim the flight starts from.
    """

    nodes: tuple[Node, ...]
    gains: tuple[np.ndarray, ...]
    spiral: dict
    start: object = None

    def system(self, j: int) -> tuple:
        """The regulator at node ``j`` as ``(A, B, C, D, y_ref, u_bias)`` (no states, D = -K)."""
        node, K = self.nodes[j], self.gains[j]
        base = self.start.controls if self.start is not None else node.trim.controls
        x0 = node.trim.state
        ref = {
            "u": x0[3],
            "v": x0[4],
            "w": x0[5],
            "p": x0[6],
            "q": x0[7],
            "r": x0[8],
            "phi": node.trim.phi,
            "theta": node.trim.theta,
        }
        bias = [float(node.trim.controls[c] - base[c]) for c in TURN_CONTROLS]
        m = len(TURN_STATES)
        return (
            np.zeros((0, 0)),
            np.zeros((0, m)),
            np.zeros((len(TURN_CONTROLS), 0)),
            -K,
            [float(ref[s]) for s in TURN_STATES],
            bias,
        )

    def block(self):
        """The regulator as one compiled block, switched over d (:class:`flightdyn.controllers.LinearSystem`)."""
        from ..controllers import LinearSystem

        return LinearSystem.scheduled(
            "d",
            [n.d for n in self.nodes],
            [self.system(j) for j in range(len(self.nodes))],
            inputs=TURN_STATES,
            controls=TURN_CONTROLS,
            interpolation="step",
            name="turn",
        )

    def blocks(self) -> tuple:
        """The controller blocks the turn flies."""
        return (self.block(),)

    def to_dict(self) -> dict:
        """The regulator as JSON writes it: states, controls, nodes, banks, gains, spiral poles."""
        return {
            "states": list(TURN_STATES),
            "controls": list(TURN_CONTROLS),
            "nodes_deg": [math.degrees(n.d) for n in self.nodes],
            "bank_deg": [math.degrees(n.trim.phi) for n in self.nodes],
            "K": [K.tolist() for K in self.gains],
            "spiral": {k: list(v) for k, v in self.spiral.items()},
        }


def spiral_pole(A: np.ndarray, states: Sequence[str]) -> float:
    """The spiral-like pole of a linear model.

    Parameters
    ----------
    A : ndarray
        The state matrix.
    states : sequence of str
        Its states (with ``phi``).

    Returns
    -------
    float
        The real eigenvalue whose unit mode shape has the largest bank-angle share (a neutral
        integrator, |lambda| < 1e-4, excluded) [1/s]; NaN if there is none.

    Examples
    --------
    >>> import numpy as np
    >>> from flightdyn.morphing.control import spiral_pole
    >>> spiral_pole(np.array([[-5.0, 0.0], [1.0, -0.02]]), ["p", "phi"])
    -0.02
    """
    i_phi = list(states).index("phi")
    lam, vec = np.linalg.eig(A)
    best, share = float("nan"), -1.0
    for j, z in enumerate(lam):
        if abs(z.imag) > 1e-9 or abs(z) < 1e-4:
            continue
        v = np.abs(vec[:, j]) / np.linalg.norm(vec[:, j])
        if v[i_phi] > share:
            best, share = float(z.real), float(v[i_phi])
    return best


def design_turn(
    ac, node_values: Sequence[float], *, altitude: float, thrust: float, bank_of, start=None, limits=None
) -> TurnController:
    """Design the turn's regulator of a family aircraft.

    Trim every node in its banked turn and design its regulator (LQR, Bryson's rule from
    :data:`TURN_LIMITS`).

    Parameters
    ----------
    ac : flightdyn.aircraft.Aircraft
        A family aircraft.
    node_values : sequence of float
        The nodes d [rad].
    altitude : float
        [m].
    thrust : float
        [N].
    bank_of : callable
        ``bank_of(d)`` [rad].
    start : flightdyn.analysis.trim.TrimResult, optional
        The flight's start.
    limits : dict, optional
        Limits that replace those of :data:`TURN_LIMITS`.

    Returns
    -------
    TurnController

    Raises
    ------
    flightdyn.errors.InputError
        If a node's closed loop is not stable (:func:`flightdyn.analysis.control_design.lqr`
        refuses it).
    """
    from ..analysis.control_design import bryson, lqr

    w = bryson(dict(TURN_LIMITS, **(limits or {})))
    values = sorted(set(float(v) for v in node_values))
    ns = nodes(ac, values, altitude=altitude, thrust=thrust, bank_of=bank_of)
    gains, spiral = [], {}
    for n in ns:
        des = lqr(
            n.ss,
            {s: w[s] for s in TURN_STATES},
            {c: w[c] for c in TURN_CONTROLS},
            states=list(TURN_STATES),
            inputs=list(TURN_CONTROLS),
        )
        K = np.asarray(des.K, float)
        sub = n.ss.subsystem(list(TURN_STATES), list(TURN_CONTROLS))
        spiral[round(math.degrees(n.d), 6)] = (
            spiral_pole(sub.A, TURN_STATES),
            spiral_pole(sub.A - sub.B @ K, TURN_STATES),
        )
        gains.append(K)
    return TurnController(tuple(ns), tuple(gains), spiral, start)
