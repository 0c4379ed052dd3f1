# Which of the PD-28's crossover valve build (pd28_crossover.yaml) drives its compression force: the
# crossover shim's diameter (a choice the tuner makes), the face shim's stock tolerance and the oil
# temperature (a small Sobol study on the stack as built).
# Run: workbench run studies/examples/own_damper/crossover_sobol.yaml
kind: sensitivity
name: pd28_crossover_sobol
description: >-
  The crossover shim's diameter (5 to 8 mm), the face shim's stock tolerance and the oil temperature:
  which of them drive the PD-28's compression force with its crossover valve as built.
seed: 2026
design:
  base: pd28_crossover.yaml
  shielding: partial
solver: dynamic
excitations:
  v030: {amplitude_m: 18.0e-3, velocity_amplitude_m_s: 0.30, samples_per_cycle: 400}
nominal_excitation: v030
parameters:                    # per-shim names: shim[k] is shim_stack.shims[k] of the design file (0: the face)
  crossover.diameter: {bounds: [5.0, 8.0], unit: mm, provenance: "design range: the crossover stock from 5 to 8 mm"}
  shim[0].thickness:  {distribution: truncnormal, tolerance: 0.015, sigmas: 2, unit: mm, provenance: "assumed: +-0.015 mm shim stock"}
  T:                  {bounds: [20, 70], unit: degC, provenance: "assumed: oil temperature in service, 20-70 degC"}
outputs:
  - peak_compression_force
  - compression_plateau
  - energy_per_cycle
method:
  name: sobol
  N: 32
  second_order: false
  bootstrap: 50
  conf_level: 0.95
  wide_interval: 0.5
