# Calibration of the J6H36-02-00 damper model against bench tests (force vs displacement and time).
# Run: workbench run studies/j6h36_calibrate.yaml   ->  reports/j6h36_calibrate/
# The calibrated design is written as a parameter file, reports/j6h36_calibrate/designs/calibrated.yaml
# (the layout of the built-in sets, each calibrated value with its interval); use it as `design: {base: <file>}`.
#
# The data file shipped here is SYNTHETIC (see its comment header and data/make_synthetic_bench.py):
# the model with f_c = 80 N, Cd1 = 0.68 and 1.3 x the reference valve gain, noise 1 % of each test's
# peak force. Its tests stay inside the damper's rating (largest chamber pressure 12.7 MPa against
# the assumed 25 MPa): one full stroke at the paper's amplitude at 0.05 m/s, two +-12 mm strokes at
# 0.1 and 0.2 m/s for the compression plateau at raising speeds. The calibration starts from the
# reference values and is not told the true ones; `known_truth` is only compared with the estimates
# in the report.
kind: calibrate
name: j6h36_calibrate
description: f_c, Cd1, Cd2 and the valve gain from three sinusoidal bench tests (24.6 mm at 0.05 m/s,
  12 mm at 0.1 and 0.2 m/s).
design:
  base: J6H36-02-00            # every parameter not calibrated keeps this set's value
data:
  path: data/j6h36_bench_synthetic.csv   # columns test_id, t_s, x_m, F_N (or x_m, v_m_s, F_N), SI units
  skip_initial_s: 0.0          # samples before this time in each test are simulated but not fitted
parameters:                    # starting values and bounds default to the design's values and 0 < Cd <= 1,
  f_c: {}                      #   f_c >= 0, valve_gain > 0
  Cd1: {}
  Cd2: {}                      # Cd2 and valve_gain enter only as Cd2*G: requested together on purpose, to show
  valve_gain: {}               #   the identifiability check (the one listed first, Cd2, is held at 0.61)
solver: [dynamic, dynamic_single_pressure]  # model forms fitted, checked and ranked (the first pass is quasi-static)
max_step_s: 1.0e-4             # simulation step between the 2 ms samples
weighting: per_test            # 1/sigma per test, re-estimated from the residuals
confidence: 0.95
identifiability:
  max_relative_ci: 0.5         # a 95 % half-width above 50 % of the estimate -> unidentifiable
  collinearity_tol: 1.0e-6     # smallest/largest singular value of the column-normalised Jacobian
bootstrap: 20                  # block-bootstrap refits, shown beside the Jacobian and HAC intervals
bootstrap_block_s: 0.1         #   each test's residuals resampled in 0.1 s blocks (50 samples, > the HAC lags)
known_truth:                   # the values the synthetic data were made with (report only)
  f_c: 80.0
  Cd1: 0.68
  valve_gain: 5.082636e-10     # 1.3 x 0.3153 x 1.24e-9 m^4
