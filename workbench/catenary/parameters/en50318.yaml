# EN 50318:2002 reference case: simple catenary, ten spans, two-mass pantograph.
# Every value carries a confidence mark (see /work/shared/reference/en50318-2002.md):
#   [2] two independent secondary sources agree; [1] one secondary source;
#   [?] not verified anywhere: an assumption of this workbench, reason in `note`.
# Values marked [?] are chosen from physics and NOT tuned to pass the acceptance ranges.
title: "EN 50318:2002 reference case (simple catenary, two-mass pantograph)"
sources:
  "[2]": "two independent secondary sources reproducing EN 50318:2002 that agree"
  "[1]": "one secondary source: a 2022 Vehicle System Dynamics paper reproducing the reference catenary"
  "[?]": "assumption of this workbench (no source); the reason is in the note"
speeds_kmh: {value: [250, 300], unit: km/h, mark: "[2]"}
catenary:
  n_spans: {value: 10, unit: "-", mark: "[1]"}
  span_length_m: {value: 60.0, unit: m, mark: "[1]"}
  dropper_positions_m: {value: [5.0, 10.5, 17.0, 23.5, 30.0, 36.5, 43.0, 49.5, 55.0], unit: m, mark: "[1]",
                        note: "from the span's left support"}
  presag_mid_span_m:
    value: 0.055
    unit: m
    mark: "[1]"
    note: >-
      "up to 55 mm at mid-span" [1]. The shape is [?]: a parabola that is zero at the first and
      last droppers, the shape the 2015 benchmark's listed pre-sags follow (to 1 mm).
  encumbrance_m:
    value: 1.2
    unit: m
    mark: "[?]"
    note: >-
      Not given. 1.2 m is the 2015 benchmark's value and typical of high-speed simple catenaries
      (1.1-1.6 m); with the messenger's sag (~0.67 m) it leaves a shortest dropper of ~0.6 m.
  contact_wire_height_m: {value: 5.3, unit: m, mark: "[?]", note: "a datum only: no effect on the dynamics"}
  contact_wire:
    tension_N: {value: 20000.0, unit: N, mark: "[1]"}
    mass_per_length_kg_per_m: {value: 1.35, unit: kg/m, mark: "[1]"}
    bending_stiffness_N_m2: {value: 195.0, unit: N m^2, mark: "[1]"}
  messenger_wire:
    tension_N: {value: 16000.0, unit: N, mark: "[1]"}
    mass_per_length_kg_per_m: {value: 1.07, unit: kg/m, mark: "[1]"}
    bending_stiffness_N_m2: {value: 131.7, unit: N m^2, mark: "[1]"}
  dropper_stiffness_N_per_m: {value: 100000.0, unit: N/m, mark: "[1]", note: "in tension"}
  dropper_slack:
    value: true
    unit: "-"
    mark: "[?]"
    note: "slack in compression, 'the usual refinement'; a wire dropper cannot push"
  dropper_mass_per_length_kg_per_m:
    value: 0.0
    unit: kg/m
    mark: "[?]"
    note: >-
      Not given; the reference as reproduced lists no dropper or clamp masses, so it is taken as
      massless (an idealised validation case). The 2015 benchmark's values are in benchmark2015.yaml.
  dropper_clamp_mass_contact_kg: {value: 0.0, unit: kg, mark: "[?]", note: "as dropper mass"}
  dropper_clamp_mass_messenger_kg: {value: 0.0, unit: kg, mark: "[?]", note: "as dropper mass"}
  messenger_support_stiffness_N_per_m: {value: 50000.0, unit: N/m, mark: "[1]"}
  steady_arm_stiffness_N_per_m: {value: 300.0, unit: N/m, mark: "[1]"}
  steady_arm_mass_kg:
    value: 0.0
    unit: kg
    mark: "[?]"
    note: "registration-arm mass not given; massless as listed (stiffness only)"
  steady_arms_hold_design_height:
    value: false
    unit: "-"
    mark: "[?]"
    note: >-
      static design: a steady (registration) arm is hinged and registers the wire sideways, so it
      carries no static vertical force; the contact wire hangs freely between the droppers either side
      of a support (~8 mm below the design height there). `true` holds it at the design height instead.
  rayleigh_alpha_per_s: {value: 0.0125, unit: 1/s, mark: "[1]"}
  rayleigh_beta_s: {value: 1.0e-4, unit: s, mark: "[1]"}
  gravity_m_per_s2: {value: 9.81, unit: m/s^2, mark: "[?]", note: "standard value"}
pantograph:
  masses_kg: {value: [7.2, 15.0], unit: kg, mark: "[2]", note: "head first: head, frame"}
  stiffnesses_N_per_m: {value: [4200.0, 50.0], unit: N/m, mark: "[2]", note: "head-frame, frame-ground"}
  dampings_N_s_per_m: {value: [10.0, 90.0], unit: N s/m, mark: "[2]", note: "head-frame, frame-ground"}
  uplift:
    value: en50367_ac_upper
    unit: N
    mark: "[?]"
    note: >-
      The reference uplift is not confirmed. Chosen from physics, not tuned: the EN 50367 AC mean
      contact-force curve Fm = 0.00097 v^2 + 70 N (v in km/h) [1] at the run's speed, a constant force
      (the mean contact force equals the mean uplift in a steady run).
  uplift_on: {value: lowest, unit: "-", mark: "[1]", note: "a constant uplift force on the frame"}
analysis:
  central_spans: {value: 2, unit: "-", mark: "[?]", note: "the two central spans of the ten"}
  filter_cutoff_Hz: {value: 20.0, unit: Hz, mark: "[1]"}
  filter_order: {value: 4, unit: "-", mark: "[?]", note: "Butterworth order, applied forward and backward (zero phase)"}
acceptance:
  mark: "[2]"
  note: "assessment over the central spans, contact force filtered at 20 Hz"
  ranges:
    mean_N: {250: [110, 120], 300: [110, 120]}
    std_N: {250: [26, 31], 300: [32, 40]}
    statistical_max_N: {250: [190, 210], 300: [210, 230]}
    statistical_min_N: {250: [20, 40], 300: [-5, 20]}
    actual_max_N: {250: [175, 210], 300: [190, 225]}
    actual_min_N: {250: [50, 75], 300: [30, 55]}
    max_support_uplift_mm: {250: [48, 55], 300: [55, 65]}
    loss_of_contact_percent: {250: [0, 0], 300: [0, 0]}
