# A redesign of the PD-28's orifice network: a cushion that brakes (>= 2 kN over 9-15 mm) without the
# 8.6 kN spike of the drawing (<= 6 kN), little force while the holes are open, robust over the oil
# temperature, with a manufacturing yield the workshop can sign. A small search, sized for the example
# (a real redesign would use the budget of studies/j6h36_redesign.yaml).
# Run: workbench run studies/examples/own_damper/redesign.yaml
kind: optimize
name: pd28_redesign
description: >-
  Soften the PD-28 extension cushion (at most 6 kN instead of 8.6 kN) while it still brakes (at least
  2 kN over 9-15 mm), robustly over the oil temperature, with a yield of at least 95 % at the stated
  tolerances.
seed: 2812
design:
  base: pd28_damper.yaml
variables:                     # SI units; steps are the standard grids
  d0:             {low: 0.40e-3, high: 1.00e-3, step: 0.01e-3}
  inlet_count:    {low: 3, high: 6}
  inlet_first:    {low: 0.0, high: 10.0e-3, step: 0.1e-3}
  inlet_gap:      {low: 0.6e-3, high: 4.0e-3, step: 0.1e-3, each: true}
  inlet_diameter: {low: 0.50e-3, high: 1.40e-3, step: 0.05e-3, each: true}
excitations:
  v010: {amplitude_m: 0.018, velocity_amplitude_m_s: 0.1, cycles: 1, samples_per_cycle: 1000}
envelopes:
  - name: extension_v010
    excitation: v010
    branch: extension
    x_unit: mm
    force_unit: kN
    points:
      - [-18.0, null, 0.6]
      - [  4.0, null, 0.6]
      - [  6.0, null, 6.0]
      - [  9.0,  2.0, 6.0]
      - [ 15.0,  2.0, 6.0]
      - [ 18.0, null, 6.0]
robust:
  conditions:
    - {T: 40.0}                # the bench temperature (the first is the nominal condition)
    - {T: 70.0}                # hot oil
objectives:
  - {output: envelope_violation, robust: worst}
  - {output: yield, direction: maximize}
constraints:
  ligament_min_m: 0.4e-3
  ligament_rows: 2
  stroke_clearance_m: 0.0
  max_chamber_pressure_Pa: 2.5e7   # the PD-28's rated pressure
  limits:
    - {output: compression_plateau, excitation: v010, min: 100.0}
search:
  sampler: auto
  trials: 300
  batch_size: 50
  population_size: 50
  crossover: sbx
  solver: dynamic
  samples_per_cycle: 250
  cycles: 1
proposals:
  count: 2
  candidates: 20
  violation_tolerance_N: 1.0
  importance: {enabled: false}
pantograph:
  compare: false
tolerances:
  samples: 16
  proposal_samples: 256
  parameters:
    inlet_diameter: {distribution: uniform, tolerance: 0.03, unit: mm, provenance: "assumed: drilled, about IT11 for 1 mm"}
    d0:             {distribution: normal, tolerance: 0.02, sigmas: 3, unit: mm, provenance: "assumed: drilled and reamed"}
    inlet_position: {distribution: normal, tolerance: 0.05, sigmas: 3, unit: mm, provenance: "assumed: CNC hole position"}
