# The PD-28's compression shim-stack valve from plate theory: Cw, Ce, lift profiles, shim stresses,
# and what the choice does to the compression plateau. Run: workbench run studies/examples/own_damper/ce.yaml
kind: ce_identification
name: pd28_ce
description: Cw and Ce of the PD-28's four-shim stack from plate theory; effect on the damper.
design:
  base: pd28_damper.yaml
ce_table: null                 # no FEA or measured table of this valve: plate theory only
flat_at: [peak]
references: [whole_face]
pressures_MPa: [0.5, 1.0, 2.0]
profile_pressure_MPa: 1.0
stack: free
excitation:
  amplitude_m: 0.018
  velocity_amplitude_m_s: 0.1
  cycles: 2
  samples_per_cycle: 800
damper_cases:
  - {label: "file's Ce and Cw", Ce: 0.32, Cw: 3.9e-10}
  - {label: "plate-theory Ce and Cw", Ce: plate, Cw: plate, flat_at: peak, reference: whole_face}
