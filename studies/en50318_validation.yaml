# EN 50318 validation of the finite-element catenary (workbench/catenary).
# Run: workbench run studies/en50318_validation.yaml     ->  reports/en50318_validation/
kind: en50318_validation
name: en50318_validation
description: >-
  The reference two-mass pantograph on the EN 50318 reference catenary at 250 and 300 km/h, every
  statistic against its acceptance range; the 2015 benchmark catenary at 275 and 320 km/h (no bands
  in hand). Values marked [?] in the parameter files are assumptions chosen from physics, not tuned.
catenaries:
  - parameter_set: en50318        # workbench/catenary/parameters/en50318.yaml
    speeds_kmh: [250, 300]
  - parameter_set: benchmark2015  # workbench/catenary/parameters/benchmark2015.yaml
    speeds_kmh: [275, 320]
element_size_m: 0.25              # converged: halving it changes sigma by < 0.1 %
time_step_s: 0.001                # converged: halving it changes sigma by < 1 %
contact_stiffness_N_per_m: 50000  # penalty contact stiffness (2015 benchmark; standard practice)
# one-at-a-time diagnostic runs of the [?] assumptions (not adopted); remove entries to save time
sensitivity: [uplift_mid_range, no_presag, linear_droppers, benchmark_masses, steady_arms_hold]
# rerun the reference case at 300 km/h with half the element size and half the time step
convergence_check: true
