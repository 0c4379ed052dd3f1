# PD-28: a worked example of an engineer's own damper, written from the design-file docs
# (docs/design-file.md) as a drawing gives the values: lengths in mm, viscosity in mPa s,
# pressures in MPa. It is an invented damper of the same family as the J6H36-02-00 (hollow rod
# with inlet holes, a shim-stack compression valve), smaller: 28 mm bore, 40 mm stroke.
# `workbench design show pd28_damper.yaml` prints every value in SI and as written here.
file: damper_design
name: PD-28
source: worked example (invented drawing PD-28-00, values chosen for the example)
units: {length: mm, pressure: MPa, viscosity: mPa s}
parameters:
  # --- body and stroke (drawing PD-28-00)
  D: 28            # bore
  d: 12            # hollow rod
  s_a: 40          # stroke
  H: 95            # inner tube height
  H_p: 12          # piston height
  # --- constant orifice and discharge
  d0: 0.5
  Cd1: 0.70
  Cd2: 0.60
  # --- shim-stack valve (spring steel shims)
  E: 206 GPa
  nu: 0.30
  r0: 2.2
  r1: 3.2
  r2: 5.2
  r_s: 6.5
  Ce: {value: 0.32, provenance: "assumed: a typical value for a clamped shim stack; no FEA of this valve yet"}
  Cw: {value: 3.9e-10, unit: m^4, provenance: "assumed: order of Kirchhoff plate theory for four 0.4 mm shims; the studies set it from the plate solver (Cw: plate)"}
  # --- oil (ISO VG 32 class damper oil) and air
  P0: 0.101325
  T: 40 degC
  T0: 20 degC
  eps0: 0.1 percent
  mu0: 32          # mPa s at 20 degC
  rho0: 870 kg/m^3
  alpha_p: 1.8e-8 1/Pa
  lambda_T: 0.033 1/K
  alpha_T: 7.0e-4 1/K
  beta_e0: 1500
  # --- leakage paths and friction
  delta1: 0.010
  L: 9
  delta2: 0.010
  l_r: 12
  delta3: 0.005
  R1: 14
  R2: 16.5
  f_c: 40 N
  # --- check, foot and relief valves, cavitation floor, rating
  check_crack: 0.02
  check_gain: 1.0e-8 m^3/(s Pa)
  foot_crack: 0.02
  foot_gain: 1.0e-8 m^3/(s Pa)
  vapour_pressure: 3 kPa
  p_transition: 100 Pa
  rated_pressure: 25
inlet_orifices:
  # position = piston displacement from mid-stroke (extension positive) at which the seat edge
  # passes the hole's centre
  holes:
    - {position: 3.0, diameter: 1.0}
    - {position: 4.2, diameter: 1.0}
    - {position: 5.8, diameter: 1.0}
    - {position: 7.0, diameter: 1.0}
    - {position: 8.6, diameter: 1.0}
outlet_orifices:
  - {symbol: d2, count: 2, diameter: 1.0}
  - {symbol: d3, count: 2, diameter: 0.9}
shim_stack:
  thicknesses: {symbols: [h1, h2, h3, h4], value: [0.4, 0.4, 0.4, 0.4]}
