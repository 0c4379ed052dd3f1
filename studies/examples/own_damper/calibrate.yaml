# Calibration of the PD-28 model against bench tests: seal friction and the orifices' discharge
# coefficient from two sinusoidal tests. The data file is SYNTHETIC (see its header and make_bench.py);
# known_truth is only compared with the estimates in the report.
# Run: workbench run studies/examples/own_damper/calibrate.yaml
kind: calibrate
name: pd28_calibrate
description: f_c and Cd1 of the PD-28 from two bench tests (18 mm at 0.05 m/s, 9 mm at 0.1 m/s).
design:
  base: pd28_damper.yaml
  Cw: plate                    # as the data were made (make_bench.py)
data:
  path: pd28_bench_synthetic.csv   # test_id, t_s, x_m, F_N in SI
parameters:
  f_c: {}
  Cd1: {}
max_step_s: 1.0e-4
confidence: 0.95
bootstrap: 0
known_truth:
  f_c: 55.0
  Cd1: 0.66
