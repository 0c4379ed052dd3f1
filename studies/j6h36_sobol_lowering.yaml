# Sobol' study of the pantograph's lowering with the J6H36-02-00 damper: which damper choices and
# operating conditions set the lowering time and the touchdown?
# Run: workbench run studies/j6h36_sobol_lowering.yaml   (report in reports/j6h36_sobol_lowering/)
# Needs the pantograph model (workbench.pantograph.lowering_metrics).
kind: sensitivity
name: j6h36_sobol_lowering
description: >-
  The pantograph lowers from the working height onto its buffers; the damper (extending as the
  frame falls) keeps the descent fast while its inlet holes are open and brakes it once the guide
  seat has covered them. The constant orifice and the inlet holes are chosen from standard drill
  sizes (discrete sets), the position of the first inlet hole within its design range, and the
  oil temperature, entrained air and discharge coefficient over their operating ranges. Outputs:
  the lowering figures of the pantograph model and the damper's loop at the bench excitation.
seed: 2024

design:
  base: J6H36-02-00
  flow_network: physical
  shielding: partial         # progressive hole coverage (smooth in s1; see j6h36_sobol.yaml)
solver: dynamic
chunk_size: 2048

excitations:
  v010: {amplitude_m: 24.619e-3, velocity_amplitude_m_s: 0.10, samples_per_cycle: 1000}

parameters:
  d0:   {values: [0.50, 0.55, 0.60, 0.65, 0.70], unit: mm,
         provenance: "design choice: standard metric drill sizes around Table 2's 0.6 mm, equally likely"}
  d1:   {values: [1.00, 1.05, 1.10, 1.15, 1.20], unit: mm,
         provenance: "design choice: standard metric drill sizes around Table 2's 1.1 mm, equally likely"}
  s1:   {bounds: [20.0, 22.0], unit: mm, provenance: "design range: Table 2's 21 mm +-1 mm"}
  T:    {bounds: [20, 70], unit: degC, provenance: "assumed: oil temperature in service, 20-70 degC"}
  eps0: {distribution: loguniform, bounds: [0.01, 1.0], unit: "%", provenance: "assumed: entrained air 0.01-1 %"}
  Cd1:  {distribution: uniform, relative_tolerance: 0.10, provenance: "assumed: +-10 % about Table 2's 0.72"}

outputs:
  - lowering_time
  - touchdown_velocity
  - peak_deceleration
  - touchdown_deceleration
  - peak_extension_force@v010
  - open_holes_force@v010

# Limits (assumed, not from a standard): a quick-exhaust lowering within 0.8 s and a touchdown below
# 2 m/s on the buffers. The nominal design meets the first (0.76 s) and breaks the second on purpose
# (2.4 m/s): the point of this study is which tolerances and conditions decide the touchdown, and
# the report gives the share of samples that break it.
limits:
  - {output: lowering_time, max: 0.8}
  - {output: touchdown_velocity, max: 2.0}

# Keyword arguments of workbench.pantograph.lowering_metrics (its defaults: dt 1 ms, up to 8 fixed-point
# passes per step). With the two-chamber damper none of the 2048 quick-exhaust lowerings is flagged by
# the model's fixed-point check at 1 ms. (With the paper's single-pressure damper 29 were, 1.4 %: its
# force jumps at v = 0 with pressure left in the chamber and the passes chatter at that turnaround.)
# A flagged run would be repeated at half the step, so no base sample is dropped from the analysis.
pantograph:
  t_end: 4.0
  # the automatic dropping device's quick exhaust: the bellows empties at once and the damper alone
  # brakes the fall, which is what this study is about (through the normal lowering throttle the
  # air sets the pace and the damper barely matters; workbench.pantograph.lowering_metrics default)
  options: {exhaust: quick_exhaust}

# Precision: the study ranks the parameters. It is meant to give every index to within +-0.2 (95 %
# bootstrap half-width): d0 carries ST >= 0.86 of every lowering output. At N = 256 the largest
# half-width is 0.16 (S1 of d0 on lowering_time); below 0.1 would take N = 1024.
method:
  name: sobol
  N: 256                     # 256 x (6 + 2) = 2048 designs, each lowered once and cycled once
  second_order: false
  bootstrap: 100
  wide_interval: 0.2

uncertainty:
  band: {bins: 60}
