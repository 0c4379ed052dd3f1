# The tests of calibrate_rig_files.yaml read from the SI file (SYNTHETIC data: make_rig_files.py).
# Run: workbench run studies/examples/rig_files/calibrate_si.yaml
kind: calibrate
name: rig_files_calibrate_si
description: f_c and Cd1 from the SI file of the two rig tests of calibrate_rig_files.yaml.
design:
  base: J6H36-02-00
data:
  path: si/bench_si.csv          # the same tests in the SI layout: test_id, t_s, x_m, F_N (tension positive)
parameters:
  f_c: {}
  Cd1: {}
max_step_s: 2.0e-4
known_truth: {f_c: 65.0, Cd1: 0.70}  # the values the synthetic data were made with (report only)
