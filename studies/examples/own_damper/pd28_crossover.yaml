# The PD-28 with its compression valve as the tuner built it: a 13 mm face shim, a 6 mm crossover
# (soft until the face shim closes the gap onto the 13 mm backing shim) and a clamp at 2.2 mm.
# Everything else is the PD-28's (extends:), and the reports list each inherited value.
file: damper_design
name: PD-28 crossover valve
source: worked example (invented valve build sheet PD-28-V2)
extends: pd28_damper.yaml
shim_stack:
  clamp_radius: 2.2 mm
  shims:                      # face to clamp
    - {diameter: 13 mm, thickness: 0.25 mm}
    - {diameter: 6 mm, thickness: 0.10 mm}    # the crossover
    - {diameter: 13 mm, thickness: 0.40 mm}
