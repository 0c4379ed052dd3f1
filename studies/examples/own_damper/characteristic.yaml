# The PD-28 damper's characteristic: F-x loop at a bench excitation, a velocity sweep, the linear
# damper beside it. Run: workbench run studies/examples/own_damper/characteristic.yaml
kind: characteristic
name: pd28_characteristic
description: F-x loop of the PD-28 at 18 mm and 0.1 m/s, a velocity sweep, a linear damper beside it.
design:
  base: pd28_damper.yaml       # the damper's own design file (mm, MPa, mPa s)
  overrides:
    T: 40 degC                 # bench oil temperature
  Cw: plate                    # the shim stack's Cw from plate theory (eq. 17)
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
