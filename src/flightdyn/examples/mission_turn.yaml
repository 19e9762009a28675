# The turn mission of the morphing MAV (D. T. Grant, "Modeling and Dynamic Analysis of a
# Multi-Joint Morphing Aircraft", M.S. thesis, University of Florida, 2009, sec. 3.4.5): a
# 270 deg turn flown by equal-but-opposite asymmetric sweep (the "turn" family: right wing
# +d, left wing -d, inboard and outboard alike), then back to straight for a window.
# The thesis gives no coordinates, dwell times or gains; every value here is designed:
mission: turn
description: a 270 deg right turn by asymmetric sweep, out through a 1 m window
start:
  north: 0 m
  east: 0 m
  altitude: 30 m
  heading: 0 deg
thrust: 2 N
duration: 12 s
step: 0.005 s             # RK4 step (well inside the stability limit of the fastest closed-loop pole, -205 1/s: 0.0136 s)
nodes: {from: 0 deg, to: 30 deg, step: 5 deg}
turn:
  bank: 55 deg            # the banked-turn trim at d = 30 deg (bank in proportion to d between the nodes)
segments:
  - {at: 0.5 s, to: 30 deg}   # into the turn
  - {at: 7.5 s, to: 0 deg}    # out of it: 270 deg of heading at the d = 30 deg trim's 38.8 deg/s
schedules:
  fast: {form: stepped, step: 5 deg, rate: 60 deg/s, dwell: 0.1 s}
  slow: {form: stepped, step: 5 deg, rate: 60 deg/s, dwell: 0.4 s}
  continuous: {form: continuous, rate: 30 deg/s}
  swept: {form: fixed, value: 30 deg}
  straight: {form: fixed, value: 0 deg}
# The window is placed on the quasi-static path: straight to 22 m north (the fast sweep's
# midpoint at 1.0 s), a circle of the d = 30 deg trim's radius (20.69 m/s at 55 deg of bank:
# R = V^2 / (g tan(phi)) = 30.6 m) about (22, 30.6) for 270 deg, out heading west from
# (-8.6, 30.6); the wall faces east 32.6 m beyond.
buildings:
  - {name: block, north: [-25 m, 5 m], east: [-20 m, -2 m], height: [0 m, 45 m]}
window: {building: block, north: -8.6 m, east: -2 m, height: 30 m, size: 1 m}
