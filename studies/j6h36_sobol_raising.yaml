# Sobol' study of the pantograph's raising impact and its touchdown with the J6H36-02-00 damper:
# which damper choices and conditions set the strike on the wire and the landing on the stops?
# Run: workbench run studies/j6h36_sobol_raising.yaml   (report in reports/j6h36_sobol_raising/)
# Needs the pantograph model (workbench.pantograph.raising_metrics / lowering_metrics).
kind: sensitivity
name: j6h36_sobol_raising
description: >-
  The pantograph rises from its housed position onto the wire through the valve plate's raising
  throttle; the damper, compressed as the frame rises, softens the strike through its shim-stack
  valve. It then lowers through the automatic dropping device's quick exhaust onto its rubber
  stops, braked by the damper's cushion once the guide seat has covered the inlet holes. The
  shim thicknesses (the stack's stiffness goes with h^3), the constant orifice d0 and the inlet-hole
  pattern are varied over design ranges around the drawing, with the oil temperature and entrained
  air over their operating ranges. Outputs: the raising impact and time to contact, the touchdown
  speed and deceleration, and the damper's compression plateau at the bench excitation.
seed: 2026

design:
  base: J6H36-02-00
  flow_network: physical
  shielding: partial         # progressive hole coverage (smooth in s1; see j6h36_sobol.yaml)
solver: dynamic
chunk_size: 2048

excitations:
  v010: {amplitude_m: 24.619e-3, velocity_amplitude_m_s: 0.10, samples_per_cycle: 1000}

parameters:
  h:    {bounds: [0.40, 0.60], unit: mm,
         provenance: "design range: Table 2's 0.5 mm shims +-0.1 mm (standard stock 0.4-0.6 mm), every shim of the stack alike"}
  d0:   {values: [0.50, 0.55, 0.60, 0.65, 0.70], unit: mm,
         provenance: "design choice: standard metric drill sizes around Table 2's 0.6 mm, equally likely"}
  d1:   {values: [1.00, 1.05, 1.10, 1.15, 1.20], unit: mm,
         provenance: "design choice: standard metric drill sizes around Table 2's 1.1 mm, equally likely"}
  s1:   {bounds: [20.0, 22.0], unit: mm, provenance: "design range: Table 2's 21 mm +-1 mm"}
  ds2:  {bounds: [2.8, 3.6], unit: mm, provenance: "design range: Table 2's 3.2 mm pair spacing +-0.4 mm"}
  T:    {bounds: [20, 70], unit: degC, provenance: "assumed: oil temperature in service, 20-70 degC"}
  eps0: {distribution: loguniform, bounds: [0.01, 1.0], unit: "%", provenance: "assumed: entrained air 0.01-1 %"}

outputs:
  - impact_force
  - time_to_contact
  - touchdown_velocity
  - touchdown_deceleration
  - compression_plateau@v010

# Keyword arguments of workbench.pantograph.raising_metrics and lowering_metrics (defaults: dt 1 ms,
# up to 8 fixed-point passes per step, a raising of up to 25 s and a lowering of up to 8 s, each
# design stopping once its figures are final). The quick exhaust (the automatic dropping device)
# applies to the lowering; the raising vents nothing before its command, so the option does not
# change it.
pantograph:
  options: {exhaust: quick_exhaust}

# Not varied here: the pneumatic drive's inputs (throttle conductances, set pressure, bellows volume)
# are parameters of the pantograph model, one set per study; this study kind samples the damper's
# parameters only.
# Cost (measured): 9,216 designs, each raised (~7 s simulated to contact and settling), lowered and
# cycled once: ~310 s of CPU, about 2.5 min on two otherwise idle cores.
method:
  name: sobol
  N: 1024                    # 1024 x (7 + 2) = 9216 designs, each raised, lowered and cycled once
  second_order: false
  bootstrap: 100
  wide_interval: 0.2

uncertainty:
  band: {bins: 60}
