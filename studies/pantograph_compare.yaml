# The paper's section 4 (Figs. 10-12) for our representative pantograph: linear vs nonlinear damper.
# Run: workbench run studies/pantograph_compare.yaml   ->  reports/pantograph_compare/
kind: pantograph_compare
name: pantograph_compare
description: >-
  Raising, operation and lowering of a representative high-speed single-arm pantograph with the
  conventional linear damper (172 kN s/m, extension only) and the J6H36-02-00 nonlinear damper,
  the pantograph raised and lowered by its pneumatic drive, operation judged on the FE catenary.
dampers:
  linear_C_N_s_per_m: 172000     # the paper's section 4
  linear_bidirectional: false
  nonlinear:
    base: J6H36-02-00            # workbench/damper/parameters/j6h36_02_00.yaml
    overrides: {}                # damper parameters by name, SI
# installation: my_pantograph.yaml   # the pantograph, an installation file relative to this study file;
#                                     left out: the shipped workbench/pantograph/parameters/dsa_representative.yaml
pantograph:
  overrides: {}                  # pantograph parameters by name, in the file's units (deg for angles)
raising:
  t_end_s: 14.0
  dt_s: 1.0e-3
  settle_band: 0.10              # +-10 % of the static contact force
  impact_window_s: 0.5
lowering:
  t_end_s: 6.0
  dt_s: 1.0e-3
  clearance_m: 0.20              # "clear of the wire": 200 mm (EN 50119 for 25 kV: 150 dynamic / 270 static, check)
  clear_time_requirement_s: 3.0  # the common requirement, to be checked
  exhausts: [lowering_throttle, quick_exhaust]   # valve plate's throttle (decides claim 3), ADD quick exhaust
operation:
  speed_km_h: 300
  speeds_km_h: [250, 300, 350]
  dt_s: 1.0e-3
  n_spans: 12
  skip_spans: 4                  # start-up transient left out of the statistics
  band: 0.3                      # normal band: nominal mean force x (1 -/+ 0.3)
  lowpass_Hz: 20
  catenary:                      # decides claim 2: the FE catenary (EN 50318 set) at every speed
    model: finite_element
    parameter_set: en50318
    element_size_m: 0.25
  cross_check:                   # the quick lumped option, shown, not used for the verdict
    model: stiffness
    damping_N_s_per_m: 0.0       # stiffness model: dashpot at the contact point
sensitivity:                     # the installation, one value at a time, the others at the file's values
  enabled: true
  working_heights_m: [0.9, 1.5, 1.8]          # damper position at the working height (file: 1.2 m)
  crank_radius_scales: [0.9, 1.1]             # lever ratio (file: 62.1 mm crank)
  raising_throttle_scales: [0.5, 2.0]         # throttle sizes, x the file's conductances
  lowering_throttle_scales: [0.5, 2.0]
  contact_dampings_N_s_per_m: [0.0]           # file: 328.6 N s/m (contact-wire impedance)
claim_thresholds:
  softer_impact_ratio: 0.9       # "softer": impact force at least 10 % lower
  raising_time_ratio: 1.1        # "not longer": time to contact and settle time at most 10 % longer
  contact_std_ratio: 0.95        # "better contact quality", at every speed: std at least 5 % lower,
  in_band_gain_points: 1.0       #   at least 1 point more of the time in the normal band,
  actual_max_ratio: 0.95         #   an actual maximum at least 5 % lower
  half_low: 0.4                  # "nearly a half": lowering-time ratio in [0.4, 0.6]
  half_high: 0.6
