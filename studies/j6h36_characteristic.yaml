# The J6H36-02-00 damper characteristic: the paper's Fig. 8 and Fig. 9.
# Run: workbench run studies/j6h36_characteristic.yaml   ->  reports/j6h36_characteristic/
kind: characteristic
name: j6h36_characteristic
description: F-x loop at the nominal bench excitation, velocity sweep, F-v characteristic, linear damper beside it.
design:
  base: J6H36-02-00            # built-in parameter set (workbench/damper/parameters/j6h36_02_00.yaml)
  overrides:                   # SI units, parameter names as in the paper
    T: 45.0                    # oil temperature [degC], Fig. 8
    eps0: 5.0e-4               # entrained air 0.05 %, Fig. 8
  flow_network: physical       # or: literal (eq. 12 as printed)
  shielding: step              # or: partial (circular-segment coverage)
excitation:                    # the nominal bench case: 24.619 mm, 0.64 Hz (0.1 m/s)
  amplitude_m: 0.024619
  frequency_Hz: 0.64
  cycles: 2                    # figures from the last cycle (the first settles from P = 0)
  samples_per_cycle: 2000
sweep:
  velocity_amplitudes_m_s: [0.02, 0.05, 0.1, 0.15, 0.2, 0.3]
linear_damper:
  C_N_s_m: 172000              # the paper's section 4
  bidirectional: false
compare_readings: true
