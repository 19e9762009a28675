"""The result of a trim: :class:`TrimResult`, the state, controls and flight condition.

Every analysis of the package returns it (or holds it: a constant-thrust branch, the trim
at the largest sideslip), and :meth:`TrimResult.to_dict` writes it by the unit rule of the
package's JSON (docs/conventions.md, "Units").
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Mapping

import numpy as np

from ...dynamics import Environment

#: the 13 states of a trim's state vector, in order
STATE_NAMES = ("north", "east", "down", "u", "v", "w", "p", "q", "r", "q0", "q1", "q2", "q3")


@dataclass(frozen=True)
class TrimResult:
    """A trimmed flight condition: the 13-state vector, the controls, and what was asked.

    Attributes
    ----------
    state : ndarray
        The 13 states (north, east, down, u, v, w, p, q, r, q0..q3), SI.
    controls : dict
        Every control of the aircraft [rad, or a fraction for a throttle].
    speed, altitude : float
        Airspeed [m/s] and altitude [m].
    alpha, beta, phi, theta, psi, gamma : float
        Angle of attack, sideslip, Euler angles and the air-path angle [rad].
    turn_rate : float
        Heading rate psi_dot [rad/s].
    thrust : float
        Thrust [N].
    nz : float
        The body-axis normal load factor (-Z/W).
    residual : ndarray
        The trim equations at the solution (body accelerations, and in a turn the lateral
        load factor times g).
    condition : str
        'level', 'climb', 'descent', 'turn', 'sideslip' or 'glide'.
    environment : Environment
        The environment the trim was computed in.
    load_factor : float
        The load factor normal to the flight path, sqrt(|F|^2 - (F.v)^2)/W with F = aero +
        thrust.
    drag, lift : float
        The aerodynamic force along and normal to the air velocity [N].
    climb_rate : float
        -down_dot [m/s].
    weight : float
        The weight [N].
    config : dict
        The configuration (morphing) variables held in the trim.
    """

    state: np.ndarray
    controls: dict[str, float]
    speed: float
    altitude: float
    alpha: float
    beta: float
    phi: float
    theta: float
    psi: float
    gamma: float
    turn_rate: float
    thrust: float
    nz: float
    residual: np.ndarray
    condition: str
    environment: Environment = field(default_factory=Environment, repr=False)
    load_factor: float = 1.0
    drag: float = float("nan")
    lift: float = float("nan")
    climb_rate: float = 0.0
    weight: float = float("nan")
    config: dict = field(default_factory=dict)

    def to_dict(self, config_units: Mapping[str, str] | None = None) -> dict:
        """The trim as a JSON-ready dictionary, by the unit rule of every output.

        Parameters
        ----------
        config_units : mapping, optional
            Units of the ``config`` values by name; a value not named is an angle [rad].

        Returns
        -------
        dict
            Angles in degrees under ``*_deg`` (``alpha_deg``, ``controls.elevator_deg``),
            rates in deg/s under ``*_deg_s`` (``turn_rate_deg_s``, ``state.p_deg_s``), the
            throttle a fraction, the rest SI (speed m/s, altitude m, forces N)
            (docs/conventions.md, "Units").
        """
        from ...results import output_dict

        deg = np.degrees
        state_units = {"p": "rad/s", "q": "rad/s", "r": "rad/s"}
        cfg_units = {k: (config_units or {}).get(k, "rad") for k in self.config}
        return {
            "condition": self.condition,
            "speed": self.speed,
            "altitude": self.altitude,
            "alpha_deg": float(deg(self.alpha)),
            "beta_deg": float(deg(self.beta)),
            "phi_deg": float(deg(self.phi)),
            "theta_deg": float(deg(self.theta)),
            "psi_deg": float(deg(self.psi)),
            "gamma_deg": float(deg(self.gamma)),
            "turn_rate_deg_s": float(deg(self.turn_rate)),
            "thrust": self.thrust,
            "drag": self.drag,
            "lift": self.lift,
            "nz": self.nz,
            "load_factor": self.load_factor,
            "climb_rate": self.climb_rate,
            "controls": output_dict(
                {k: float(v) for k, v in self.controls.items()},
                {k: ("1" if k.startswith("throttle") else "rad") for k in self.controls},
            ),
            "state": output_dict({n: float(v) for n, v in zip(STATE_NAMES, self.state)}, state_units),
            "residual_norm": float(np.linalg.norm(self.residual)),
            **(
                {"config": output_dict({k: float(v) for k, v in self.config.items()}, cfg_units)} if self.config else {}
            ),
        }

    def initial_guess(self) -> dict:
        """The unknowns of this trim, for warm-starting a neighbouring one.

        Returns
        -------
        dict
            ``alpha``, ``beta``, ``phi``, ``psi_dot`` and the controls, to pass as
            ``trim(..., x0=)``.
        """
        return {"alpha": self.alpha, "beta": self.beta, "phi": self.phi, "psi_dot": self.turn_rate, **self.controls}
