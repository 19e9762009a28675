"""Index layout of the flat parameter arrays the compiled engine runs on.

Every model of an aircraft is packed into flat float64/int64 arrays (its parameters) and
evaluated by one arithmetic-only kernel (:mod:`flightdyn.engine.kernels`); this module
names the slots so that no kernel or packer uses a bare number.  Nothing here imports numba.
"""

from __future__ import annotations

# ---- stability-derivative parameter vector (aero/derivatives.py, DERIVATIVE_NAMES order first)
(
    CL0,
    CLA,
    CLAD,
    CLQ,
    CD0,
    CDA,
    K,
    CM0,
    CMA,
    CMAD,
    CMQ,
    CY0,
    CYB,
    CYP,
    CYR,
    CROLL0,
    CLLB,
    CLLP,
    CLLR,
    CN0,
    CNB,
    CNP,
    CNR,
) = range(23)  # CLL*: rolling moment
# the cross-coupling derivatives of an asymmetric airplane (AVL's full stability matrix)
(CLIFTB, CLIFTP, CLIFTR, CYA, CYQ, CLLA, CLLQ, CMB, CMP, CMR, CNA, CNQ) = range(23, 35)
A_STALL_POS = 35  # blend centre, positive stall [rad] (inf: no stall)
A_STALL_NEG = 36  # blend centre, negative stall [rad]
STALL_SHARP = 37  # blend sharpness [1/rad]
CN90 = 38  # flat-plate normal-force coefficient at 90 deg
AXES = 39  # 0: stability axes, 1: body axes
ND = 40  # length of the derivative vector
NCO = 6  # coefficients per control: CL CD CY Cl Cm Cn
NAERO_OUT = 8  # CX CY CZ Cl Cm Cn (body axes), CL, CD (lift and drag)

# ---- aero model type codes (AI[0]) and int-parameter slots
AERO_DERIVATIVE, AERO_ROTARY, AERO_CONFIG_TABLE = 0, 1, 2
# AI: [type, n_controls, uses_alpha_dot, table_a, table_b, n_config]
AI_TYPE, AI_NC, AI_USES_AD, AI_TABLE_A, AI_TABLE_B, AI_NCFG = range(6)
NAI = 8
# rotary AF after D and Dc: [alpha_start, alpha_full]; AI_TABLE_A: rotary table (alpha, omega),
# AI_TABLE_B: rudder unshielded fraction over |alpha| (-1: none); control-power codes follow NAI
CP_ONE, CP_COS, CP_RUDDER = 0, 1, 2

# ---- mass model type codes (MI[0])
MASS_CONSTANT, MASS_TIME_TABLE, MASS_POINT_MASSES = 0, 1, 2
# MI: [type, table (time table) or n_moving, cg_moves, n_stages_max]
MI_TYPE, MI_TABLE, MI_CG_MOVES = 0, 1, 2
NMI = 4
# mass state vector (kernel output): m, cg(3), I(9), Idot(9), Iinv(9), row-major
MS_M, MS_CG, MS_I, MS_IDOT, MS_IINV = 0, 1, 4, 13, 22
NMS = 31
# point-mass record in MF (after the fixed part m, r(3), I(9)):
#   m, r0(3), I_own(9), n_stages, then n_stages x [pivot(3), axis(3), config index, gain]
PM_FIXED = 13
PM_STAGE = 8

# ---- propulsion rows E[k]: type, max_thrust, disc_area, rated_power, efficiency,
#      position(3), direction(3), throttle control index, the engine's own throttle control
#      index (-1: none; the engine runs at throttle x its own throttle)
ENG_CONSTANT, ENG_MOMENTUM = 0, 1
ENG_THROTTLE, ENG_OWN_THROTTLE = 11, 12
NE = 13

# ---- tables: TI rows [ndim, grid_offset, value_offset, n_values, mode, size_0 .. size_7]
TAB_NDIM, TAB_GRID, TAB_VAL, TAB_NV, TAB_MODE, TAB_SIZE = 0, 1, 2, 3, 4, 5
TAB_MAXDIM = 8
NTI = TAB_SIZE + TAB_MAXDIM
TAB_LINEAR, TAB_STEP = 0, 1

# ---- environment vector ENV: g, wind n e d, turbulence record table (-1: none);
#      gusts G[k]: amplitude, start, duration, dir(3)
ENV_G, ENV_WIND, ENV_TURB = 0, 1, 4
NENV = 5
NG = 6

# ---- configuration schedule CI: [table (-1: none), smooth, n_config, bus length, inertia-rate terms on]
CFG_TABLE, CFG_SMOOTH, CFG_N, CFG_NBUS, CFG_IDOT = 0, 1, 2, 3, 4
NCI = 5

# ---- engine outputs (one row per evaluated state)
(OUT_V, OUT_ALPHA, OUT_BETA, OUT_NZ, OUT_NY, OUT_NX, OUT_QBAR, OUT_MACH, OUT_THRUST, OUT_ALPHA_DOT, OUT_RHO) = range(11)
OUT_F = 11  # total force without gravity (3), body axes
OUT_M = 14  # total moment about the cg (3)
OUT_FA = 17  # aerodynamic force (3)
OUT_MA = 20  # aerodynamic moment about the cg (3)
OUT_CO = 23  # CX CY CZ Cl Cm Cn about the aero reference point (6)
OUT_UAIR = 29  # air-relative u, v, w (3)
NOUT = 32

# ---- the measurement bus controllers read (state-only quantities: no algebraic loops)
BUS_NAMES = (
    "t",
    "north",
    "east",
    "altitude",
    "u",
    "v",
    "w",
    "p",
    "q",
    "r",
    "phi",
    "theta",
    "psi",
    "V",
    "alpha",
    "beta",
    "qbar",
    "mach",
    "h_dot",
    "phi_dot",
    "theta_dot",
    "psi_dot",
    "north_dot",
    "east_dot",
    "gamma",
)
BUS = {n: i for i, n in enumerate(BUS_NAMES)}
NBUS_BASE = len(BUS_NAMES)
BUS_UNITS = {
    "t": "s",
    "north": "m",
    "east": "m",
    "altitude": "m",
    "u": "m/s",
    "v": "m/s",
    "w": "m/s",
    "p": "rad/s",
    "q": "rad/s",
    "r": "rad/s",
    "phi": "rad",
    "theta": "rad",
    "psi": "rad",
    "V": "m/s",
    "alpha": "rad",
    "beta": "rad",
    "qbar": "Pa",
    "mach": "1",
    "h_dot": "m/s",
    "phi_dot": "rad/s",
    "theta_dot": "rad/s",
    "psi_dot": "rad/s",
    "north_dot": "m/s",
    "east_dot": "m/s",
    "gamma": "rad",
}
#: exact kinematic rate of a bus signal (for a PID's derivative term without a filter)
BUS_RATE = {
    "altitude": "h_dot",
    "phi": "phi_dot",
    "theta": "theta_dot",
    "psi": "psi_dot",
    "north": "north_dot",
    "east": "east_dot",
}

# ---- controller blocks: KI rows and their slots
CTL_FILTER, CTL_PID, CTL_STATE_FEEDBACK, CTL_LINEAR = 1, 2, 3, 4
# common: [type, state_offset, gain_table (-1: none), schedule bus index (-1: none), kf_offset, kl_offset]
KI_TYPE, KI_STATE, KI_GAINS, KI_SCHED, KI_KF, KI_KL = range(6)
# filter: KI_A input bus, KI_B output bus;  PID: KI_A measure bus, KI_B control, KI_C rate bus (-1: filtered)
# state feedback: KI_A n_states, KI_B n_controls, KI_C n_integrators (lists in KL: states, controls, measures)
# linear system: KI_A n_states, KI_B n_inputs, KI_C n_controls (lists in KL: inputs, controls)
KI_A, KI_B, KI_C = 6, 7, 8
NKI = 10
# PID KF: setpoint, out_min, out_max, derivative filter tf, constant gains kp ki kd
# state feedback KF: reference values (n_states), setpoints (n_integrators), constant K (row-major)
# linear system KF: its gain vector [A, B, C, D (row-major), input references, output biases]
