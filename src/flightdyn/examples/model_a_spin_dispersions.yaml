# Dispersions for a spin-recovery Monte Carlo of model A (flightdyn montecarlo model-a --scenario model-a-spin --dispersions model-a-spin-dispersions): mass, inertias, entry speed
# Keys are dotted paths into the aircraft file (model-a) or the scenario (model-a-spin); a % is
# relative to the nominal value of the field (docs/scale.md, "Dispersion files").  The principal
# moments must obey the triangle inequality Izz <= Ixx + Iyy (1084 against 1146 kg m^2
# nominally): with 1.5 % on Ixx and Izz the margin of 62 kg m^2 is 3.4 standard deviations of
# Izz - Ixx (about one run in 2,600 breaks it; such a run is counted as failed with that
# reason, not flown).
mass.mass: {normal: {std: 3 %}}          # about 20 kg on the 680 kg airplane
mass.Ixx: {normal: {std: 1.5 %}}
mass.Izz: {normal: {std: 1.5 %}}
initial.state.u: {uniform: {low: -5 %, high: +5 %}}   # the speed at the stall entry
correlation:
  - [mass.mass, mass.Izz, 0.7]           # a heavier airplane carries its load off the cg
outcomes: [altitude_min, r_max, alpha_max]
events:
  low_recovery: "altitude_min < 1680 m"  # the lowest point, after the recovery at 25 s
