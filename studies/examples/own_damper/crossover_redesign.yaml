# A redesign of the PD-28's crossover valve as built (pd28_crossover.yaml) from the workshop's shim stock:
# the crossover's diameter and the backing shim's thickness from the catalogue, with the bleed orifice,
# for a compression force of at most 1.5 kN at 0.3 m/s that still damps (plateau >= 150 N), the shims
# below the steel's yield. A small search, sized for the example.
# Run: workbench run studies/examples/own_damper/crossover_redesign.yaml
kind: optimize
name: pd28_crossover_redesign
description: >-
  Choose the crossover shim's diameter and the backing shim's thickness from stock, and the bleed
  orifice, for the lowest compression force peak at 0.3 m/s that keeps a compression plateau of at
  least 150 N, every shim below 1.2 GPa.
seed: 2026
design:
  base: pd28_crossover.yaml
shim_catalogue:                # the workshop's stock shims
  unit: mm
  diameters: [5, 6, 7, 8, 9, 10]
  thicknesses: [0.30, 0.35, 0.40, 0.45]
variables:                     # SI units; per-shim names: shim[k] is shim_stack.shims[k] (0: the face shim)
  d0:                 {low: 0.40e-3, high: 1.00e-3, step: 0.05e-3}
  crossover.diameter: {catalogue: true}
  shim[2].thickness:  {catalogue: true}
excitations:
  v030: {amplitude_m: 0.018, velocity_amplitude_m_s: 0.3, cycles: 1, samples_per_cycle: 400}
objectives:
  - {output: peak_compression_force, excitation: v030}
constraints:
  ligament_min_m: null
  stroke_clearance_m: null
  max_chamber_pressure_Pa: 2.5e7   # the PD-28's rated pressure
  shim_stress_allowable_Pa: 1.2e9  # assumed: hardened spring-steel shims, yield about 1.4 GPa, with a margin
  limits:
    - {output: compression_plateau, excitation: v030, min: 150.0}
search:
  sampler: auto
  trials: 60
  batch_size: 20
  population_size: 20
  solver: dynamic
  samples_per_cycle: 250
  cycles: 1
proposals:
  count: 2
  candidates: 10
  importance: {enabled: false}
pantograph:
  compare: false
