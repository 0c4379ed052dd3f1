# The PD-28 with its crossover shim stack as built (pd28_crossover.yaml): the same characteristic study.
# Run: workbench run studies/examples/own_damper/crossover_characteristic.yaml
kind: characteristic
name: pd28_crossover_characteristic
description: F-x loop of the PD-28 with its crossover shim stack as built.
design:
  base: pd28_crossover.yaml
  overrides:
    T: 40 degC                 # bench oil temperature
excitation:
  amplitude_m: 0.018
  velocity_amplitude_m_s: 0.1
  cycles: 2
  samples_per_cycle: 800
sweep:
  velocity_amplitudes_m_s: [0.05, 0.1, 0.2]
linear_damper:
  C_N_s_m: 60000
  bidirectional: false
compare_readings: false
