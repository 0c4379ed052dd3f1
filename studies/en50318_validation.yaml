# EN 50318 validation of the finite-element catenary (workbench/catenary).
# Run: workbench run studies/en50318_validation.yaml     ->  reports/en50318_validation/
kind: en50318_validation
name: en50318_validation
description: >-
  The reference two-mass pantograph on the EN 50318 reference catenary at 250 and 300 km/h, every
  statistic against its acceptance range; the 2015 benchmark catenary at 275 and 320 km/h (no bands
  in hand). Values marked [?] in the parameter files are inferences from sources and physics, not
  tuned; every alternative to them is run one at a time and tabulated.
catenaries:
  - parameter_set: en50318        # workbench/catenary/parameters/en50318.yaml
    speeds_kmh: [250, 300]
  - parameter_set: benchmark2015  # workbench/catenary/parameters/benchmark2015.yaml
    speeds_kmh: [275, 320]
element_size_m: 0.25              # converged: halving it changes sigma by < 0.1 %
time_step_s: 0.001                # converged: halving it changes sigma by < 1 %
contact_stiffness_N_per_m: 50000  # penalty contact stiffness (2015 benchmark; standard practice)
# one-at-a-time alternatives to the adopted inputs (none adopted); remove entries to save time
sensitivity:
  - uplift_en50367           # the EN 50367 AC curve instead of the constant 120 N (batched: no extra run)
  - uplift_mid_range         # constant 115 N (batched)
  - presag_55mm              # the 2015 benchmark's 55 mm mid-span pre-sag
  - free_steady_arms         # steady arms carrying no static force
  - linear_droppers          # droppers that also push
  - benchmark_masses         # the 2015 benchmark's dropper and clamp masses
  - steady_arm_1kg           # a 1 kg steady arm
  - contact_stiffness_100kN  # penalty contact stiffness 100 kN/m
  - contact_stiffness_200kN  # penalty contact stiffness 200 kN/m
  - spans_20                 # twenty spans instead of ten
  - four_central_spans       # statistics over four central spans (post-processing only)
  - one_way_filter           # one-way Butterworth (post-processing only)
  - ideal_filter             # ideal FFT filter (post-processing only)
# rerun the reference case at 300 km/h with half the element size and half the time step
convergence_check: true
