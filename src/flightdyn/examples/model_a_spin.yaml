# Scenario: model A (tail 4) stalled at idle, pro-spin controls from 2 s, recovery at 25 s, 40 s
aircraft: model-a
description: >
  Spin entry and recovery in the 6-DOF engine with the rotary-balance model of model A
  (TM-4009 strip theory tables blended with the attached-flow derivatives).  From a glide at
  32 m/s and 8 deg angle of attack: stick full back (elevator -25 deg, trailing edge up) from
  2 s, full right rudder (-25 deg) from 3 s; at 25 s full left rudder for 2 s with the stick
  forward (+5 deg) from 25.5 s to 27 s, then neutral controls.  The same schedule as
  flightdyn.analysis.spin.entry.simulate_spin_entry; `flightdyn spin-modes model-a --fly`
  compares the developed spin with the predicted equilibrium.
initial:
  state:
    altitude: 3000 m
    u: 31.69 m/s
    w: 4.45 m/s
    theta: 5 deg
inputs:
  elevator: {type: table, time: [0 s, 2 s, 3.5 s, 25.5 s, 25.8 s, 27 s, 27.3 s], value: [0 deg, 0 deg, -25 deg, -25 deg, 5 deg, 5 deg, 0 deg], absolute: true}
  rudder: {type: table, time: [0 s, 3 s, 3.5 s, 25 s, 25.3 s, 27 s, 27.3 s], value: [0 deg, 0 deg, -25 deg, -25 deg, 25 deg, 25 deg, 0 deg], absolute: true}
duration: 40 s
dt: 0.02 s
stop: {altitude_min: 0 m, rate_max: 20 rad/s}
