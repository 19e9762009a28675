"""The mass data of the spin analyses: mass and body-axis inertias about the cg.

The spin balances need only these five numbers; :func:`mass_data` takes them from a loaded
:class:`~flightdyn.aircraft.Aircraft` (``flightdyn.load_aircraft``), at t = 0.
"""

from __future__ import annotations

from dataclasses import dataclass


@dataclass(frozen=True)
class MassData:
    """Mass [kg] and body-axis inertias [kg m^2] about the cg.

    Parameters
    ----------
    mass : float
        Mass [kg].
    Ixx, Iyy, Izz : float
        Moments of inertia about the body axes [kg m^2].
    Ixz : float, optional
        Product of inertia [kg m^2], positive in the usual aircraft sign (the tensor holds
        -Ixz off the diagonal).  Default 0.
    """

    mass: float
    Ixx: float
    Iyy: float
    Izz: float
    Ixz: float = 0.0

    @classmethod
    def from_aircraft(cls, aircraft) -> "MassData":
        """The mass data of a loaded aircraft (at t = 0); the same as :func:`mass_data`."""
        return mass_data(aircraft)


def mass_data(aircraft) -> MassData:
    """The :class:`MassData` of an :class:`~flightdyn.aircraft.Aircraft` (at t = 0).

    Parameters
    ----------
    aircraft : Aircraft
        A loaded aircraft (``flightdyn.load_aircraft``).

    Returns
    -------
    MassData
        Its mass and inertias about the cg.

    Examples
    --------
    >>> import flightdyn as fd
    >>> mass_data(fd.load_aircraft("model-a"))
    MassData(mass=680.0, Ixx=582.0, Iyy=564.0, Izz=1084.0, Ixz=0.0)
    """
    ms = aircraft.mass.state(0.0)
    I = ms.inertia
    return MassData(float(ms.mass), float(I[0, 0]), float(I[1, 1]), float(I[2, 2]), -float(I[0, 2]))
