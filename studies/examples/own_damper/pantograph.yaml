# The PD-28 in the pantograph it is fitted to (px22_pantograph.yaml): raising, operation on the FE
# catenary and lowering, the conventional linear damper beside it. A small version of
# studies/pantograph_compare.yaml (one operating speed, no installation sensitivity).
# Run: workbench run studies/examples/own_damper/pantograph.yaml
kind: pantograph_compare
name: pd28_pantograph
description: >-
  Raising, operation at 250 km/h and lowering of the PX-22 regional pantograph with a linear damper
  and with the PD-28 nonlinear damper.
installation: px22_pantograph.yaml
dampers:
  linear_C_N_s_per_m: 60000      # a conventional damper of the same size, extension only
  linear_bidirectional: false
  nonlinear:
    base: pd28_damper.yaml
    Cw: plate
raising:
  t_end_s: 14.0
  dt_s: 1.0e-3
lowering:
  t_end_s: 6.0
  dt_s: 1.0e-3
  exhausts: [lowering_throttle, quick_exhaust]
operation:
  speed_km_h: 250
  speeds_km_h: [250]
  dt_s: 1.0e-3
  n_spans: 8
  skip_spans: 3
  catenary:
    model: finite_element
    parameter_set: en50318
    element_size_m: 0.5
  cross_check:
    model: stiffness
    damping_N_s_per_m: 0.0
sensitivity:
  enabled: false
