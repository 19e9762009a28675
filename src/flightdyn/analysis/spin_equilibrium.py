"""The spin analyses under one name: re-exports of :mod:`flightdyn.analysis.spin` (docs/spin.md)."""

from ..atmosphere import G0
from .spin.controls import CONTROL_SETS
from .spin.controls import spin_controls
from .spin.controls import spin_setting
from .spin.entry import SpinEntryResult
from .spin.entry import recovery_inputs
from .spin.entry import simulate_spin_entry
from .spin.equilibrium import SpinEquilibrium
from .spin.equilibrium import SpinModes
from .spin.equilibrium import find_spin_modes
from .spin.equilibrium import find_spin_modes_model
from .spin.equilibrium import model_residuals
from .spin.equilibrium import observed_modes
from .spin.equilibrium import residuals
from .spin.helical import HelicalSpin
from .spin.helical import find_helical_spins
from .spin.helical import helical_spin_equations
from .spin.helical import solve_helical_spin
from .spin.mass import MassData
from .spin.mass import mass_data
from .spin.sideslip import refine_with_sideslip
from .spin.sideslip import sideslip_residuals
from .spin.sideslip import sideslip_residuals_grid
from .spin.stability import HELICAL_GEOMETRY
from .spin.stability import HELIX_MATCH_ALPHA_DEG
from .spin.stability import HELIX_MATCH_OMEGA
from .spin.stability import SPIN_STATES
from .spin.stability import STABILITY_TOL
from .spin.stability import LinearSpinStability
from .spin.stability import constant_density_environment
from .spin.stability import equilibrium_with_linear_stability
from .spin.stability import helical_state
from .spin.stability import helical_with_linear_stability
from .spin.stability import linear_spin_stability
from .spin.stability import spin_state
from .spin.stability import stationarity_residual
from .spin.stability import wings_level_state
from .spin.stability import with_linear_stability
from .spin.survey import SpinModeSurvey
from .spin.survey import survey_spin_modes

__all__ = [
    "CONTROL_SETS",
    "G0",
    "HELICAL_GEOMETRY",
    "HELIX_MATCH_ALPHA_DEG",
    "HELIX_MATCH_OMEGA",
    "SPIN_STATES",
    "STABILITY_TOL",
    "HelicalSpin",
    "LinearSpinStability",
    "MassData",
    "SpinEntryResult",
    "SpinEquilibrium",
    "SpinModeSurvey",
    "SpinModes",
    "constant_density_environment",
    "equilibrium_with_linear_stability",
    "find_helical_spins",
    "find_spin_modes",
    "find_spin_modes_model",
    "helical_spin_equations",
    "helical_state",
    "helical_with_linear_stability",
    "linear_spin_stability",
    "mass_data",
    "model_residuals",
    "observed_modes",
    "recovery_inputs",
    "refine_with_sideslip",
    "residuals",
    "sideslip_residuals",
    "sideslip_residuals_grid",
    "simulate_spin_entry",
    "solve_helical_spin",
    "spin_controls",
    "spin_setting",
    "spin_state",
    "stationarity_residual",
    "survey_spin_modes",
    "wings_level_state",
    "with_linear_stability",
]
