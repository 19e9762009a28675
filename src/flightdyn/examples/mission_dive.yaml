# The dive mission of the morphing MAV (D. T. Grant, "Modeling and Dynamic Analysis of a
# Multi-Joint Morphing Aircraft", M.S. thesis, University of Florida, 2009, sec. 3.4.4):
# cruise unswept, sweep back symmetrically for the dive (outboard at twice the inboard, the
# "dive" family: d is the outboard angle), back to nominal for a window 10 m lower.
# The thesis gives no coordinates, dwell times or gains; every value here is designed:
mission: dive
description: a 10 m dive through a 1 m window 60 m ahead, sweeping the wings back for the dive
start:
  north: 0 m
  east: 0 m
  altitude: 30 m          # level 2 N trim of the start configuration (the thesis's cruise)
  heading: 0 deg
thrust: 2 N               # held for the whole flight (the thesis's constant two newtons)
duration: 5 s             # the window is reached at about 2.6 s (the thesis's time axes run to 10 s)
step: 0.005 s             # RK4 step (well inside the stability limit of the fastest closed-loop pole, -205 1/s: 0.0136 s)
nodes: {from: 0 deg, to: 30 deg, step: 5 deg}   # trims, linear models and gain switching
controller:
  altitude_command: 20 m  # the window's height: a 10 m dive (the altitude axis of Fig. 3-33 spans 12 m)
  nominal: 0 deg          # gain set 1 (the thesis switches two sets with the configuration)
  swept: 30 deg           # gain set 2: fully swept back, 15 / 30 deg inboard / outboard
segments:                 # configuration targets of the morphing variants
  - {at: 0 s, to: 30 deg}     # sweep back for the dive as the altitude command is given
  - {at: 1.5 s, to: 0 deg}    # back to nominal for the window (the thesis regains level flight in about 2.2 s)
schedules:
  fast: {form: stepped, step: 5 deg, rate: 60 deg/s, dwell: 0.1 s}        # full sweep in 1.0 s (the thesis's fast case)
  slow: {form: stepped, step: 5 deg, rate: 60 deg/s, dwell: 0.4 s}        # 2.5 s to full sweep, cut short at 1.5 s
  continuous: {form: continuous, rate: 30 deg/s}                           # a steady sweep over 1 s
  swept: {form: fixed, value: 30 deg}                                      # the whole mission swept back
  straight: {form: fixed, value: 0 deg}                                    # the whole mission unswept
buildings:
  - {name: block, north: [60 m, 75 m], east: [-20 m, 20 m], height: [0 m, 40 m]}
window: {building: block, north: 60 m, east: 0 m, height: 20 m, size: 1 m}
