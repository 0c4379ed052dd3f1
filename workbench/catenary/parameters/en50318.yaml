# EN 50318:2002 reference case: simple catenary, ten spans, two-mass pantograph.
# Every value carries a confidence mark (the marks of docs/en50318-reference.md, which lists the
# values with their sources):
#   [2] two independent secondary sources agree; [1] one secondary source;
#   [?] not verified anywhere: an assumption of this workbench, reason in `note`.
# Values marked [?] are chosen from physics and sources, NOT tuned to pass the acceptance ranges;
# nothing continuous is fitted to the ranges. Every alternative to a [?] choice is run as a
# sensitivity row of the en50318_validation study (studies/en50318_validation.yaml).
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
    value: 0.0
    unit: m
    mark: "[?]"
    note: >-
      No pre-sag, inferred: the "up to 55 mm at mid-span" seen for this case [1] most likely belongs
      to the 2015 benchmark (its listed pre-sags are 0/24/41/52/55 mm) and the 2018 edition, not to the
      2002 reference case. With 55 mm in the benchmark's parabolic shape and this catenary's elasticity
      (about 0.20 mm/N at the first dropper, 0.46 mm/N at mid-span) the pre-sag over-compensates: over
      the central spans the head travels 43-45 mm peak to peak at 250-300 km/h (30-33 mm without it)
      and sigma at 300 km/h is about 47 N against the 32-40 N range, about 34 N without it.
      Alternative run: sensitivity case `presag_55mm`.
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
    value: true
    unit: "-"
    mark: "[?]"
    note: >-
      Inferred: the usual static design holds the contact wire at its design height at the supports,
      the steady arm carrying the static force there (66 N each here); an arm that carries no
      static force leaves a dip of 8.0 mm at every support, which a designed catenary does not
      have. Alternative run: sensitivity case `free_steady_arms`.
  rayleigh_alpha_per_s: {value: 0.0125, unit: 1/s, mark: "[1]"}
  rayleigh_beta_s: {value: 1.0e-4, unit: s, mark: "[1]"}
  gravity_m_per_s2: {value: 9.81, unit: m/s^2, mark: "[?]", note: "standard value"}
pantograph:
  masses_kg: {value: [7.2, 15.0], unit: kg, mark: "[2]", note: "head first: head, frame"}
  stiffnesses_N_per_m: {value: [4200.0, 50.0], unit: N/m, mark: "[2]", note: "head-frame, frame-ground"}
  dampings_N_s_per_m: {value: [10.0, 90.0], unit: N s/m, mark: "[2]", note: "head-frame, frame-ground"}
  uplift:
    value: 120.0
    unit: N
    mark: "[?]"
    note: >-
      The reference uplift is not confirmed: a constant 120 N on the frame, inferred. The ranges give
      the same 110-120 N mean at both speeds, so the force is one constant for both speeds; 120 N is
      what secondary sources and a published FE reproduction of the case (Fm 118.2 / 118.7 N at
      250 / 300 km/h) point to. The EN 50367 AC curve 0.00097 v^2 + 70 N (130.6 / 157.3 N) cannot
      give the ranges' mean at both speeds. Alternative runs: sensitivity cases `uplift_en50367`
      and `uplift_mid_range` (115 N).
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
