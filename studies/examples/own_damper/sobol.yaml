# Which tolerances and operating conditions drive the PD-28's force loop (a small Sobol study).
# Run: workbench run studies/examples/own_damper/sobol.yaml
kind: sensitivity
name: pd28_sobol
description: >-
  Drill tolerances of the PD-28's orifices, its shim-stock tolerance and the oil temperature:
  which of them drive the peak extension force, the compression plateau and the energy per cycle.
seed: 2024
design:
  base: pd28_damper.yaml
  shielding: partial
  Cw: plate
solver: dynamic
excitations:
  v010: {amplitude_m: 18.0e-3, velocity_amplitude_m_s: 0.10, samples_per_cycle: 400}
nominal_excitation: v010
parameters:
  d0: {distribution: normal, tolerance: 0.02, unit: mm, provenance: "assumed: +-0.02 mm (3 sigma), reamed"}
  d1: {distribution: normal, tolerance: 0.03, unit: mm, provenance: "assumed: +-0.03 mm (3 sigma) drill tolerance"}
  h1: {distribution: truncnormal, tolerance: 0.015, sigmas: 2, unit: mm, provenance: "assumed: +-0.015 mm shim stock"}
  T:  {bounds: [20, 70], unit: degC, provenance: "assumed: oil temperature in service, 20-70 degC"}
outputs:
  - peak_extension_force
  - compression_plateau
  - energy_per_cycle
method:
  name: sobol
  N: 64
  second_order: false
  bootstrap: 50
  conf_level: 0.95
  wide_interval: 0.5
