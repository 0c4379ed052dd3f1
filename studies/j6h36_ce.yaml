# The J6H36-02-00 compression shim-stack valve: Cw and Ce (the paper's sec. 2.2.5.2, Table 1),
# and what the choice does to the damper's compression plateau.
# Run: workbench run studies/j6h36_ce.yaml   ->  reports/j6h36_ce/
kind: ce_identification
name: j6h36_ce
description: Cw from plate theory, Ce from plate theory and from Table 1, lift profiles, shim stresses, Mindlin correction, effect on the damper.
design:
  base: J6H36-02-00              # the shim geometry (r0, r1, r2, r_s, h1..h5, E, nu) comes from here
ce_table: data/table1_ce.csv     # the paper's Table 1 (FEA and uniform-pressure lifts), path relative to this file
ce_table_label: the paper's Table 1 (FEA of the J6H36-02-00 compression valve)
flat_at: [peak, zero]            # shapes of the quadratic decay: p = P(1 - x^2) and p = P(1 - x)^2
references: [whole_face, plateau]  # uniform reference pressure over r0..r_s, or over r1..r2
pressures_MPa: [0.5, 1.0, 1.5, 2.0, 2.5]   # Table 1's pressure levels
profile_pressure_MPa: 1.0        # the pressure of the w(r) figure
stack: free                      # free-sliding shims (eq. 17); or: locked
excitation:                      # the nominal bench case (Fig. 8)
  amplitude_m: 0.024619
  frequency_Hz: 0.64
  cycles: 2
  samples_per_cycle: 2000
damper_cases:                    # Ce and Cw: a number, "plate", or a table path (relative to this file)
  - {label: "paper Ce 0.3153, plate Cw", Ce: 0.3153, Cw: plate}
  - {label: "plate-theory Ce, plate Cw", Ce: plate, Cw: plate, flat_at: peak, reference: whole_face}
  - {label: "Table 1 Ce and Table 1 Cw (FEA absolute lift)", Ce: data/table1_ce.csv, Cw: data/table1_ce.csv}
