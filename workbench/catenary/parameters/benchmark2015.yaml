# The 2015 pantograph-catenary interaction benchmark: Bruni S. et al., "The results of the
# pantograph-catenary interaction benchmark", Vehicle System Dynamics 53(3) (2015) 412-435.
# Marks as in docs/en50318-reference.md: [1] = parameters as held in a public UI's
# defaults; [?] = assumption of this workbench (reason in `note`). The benchmark's result bands
# are not in hand: this set has no acceptance ranges.
title: "2015 pantograph-catenary benchmark (Bruni et al., VSD 53(3), 2015)"
sources:
  "[1]": "Bruni et al. 2015, parameters as held in a public UI's defaults"
  "[?]": "assumption of this workbench (no source); the reason is in the note"
speeds_kmh: {value: [275, 320], unit: km/h, mark: "[1]"}
catenary:
  n_spans: {value: 10, unit: "-", mark: "[?]", note: "number of spans not in hand; ten as in EN 50318"}
  span_length_m: {value: 55.0, unit: m, mark: "[1]"}
  dropper_positions_m: {value: [4.5, 10.25, 16.0, 21.75, 27.5, 33.25, 39.0, 44.75, 50.5], unit: m, mark: "[1]",
                        note: "9 droppers from 4.5 m in 5.75 m steps"}
  presag_at_droppers_m: {value: [0.0, 0.024, 0.041, 0.052, 0.055, 0.052, 0.041, 0.024, 0.0], unit: m, mark: "[1]"}
  encumbrance_m: {value: 1.2, unit: m, mark: "[1]"}
  contact_wire_height_m: {value: 5.3, unit: m, mark: "[?]", note: "a datum only: no effect on the dynamics"}
  contact_wire:
    tension_N: {value: 22000.0, unit: N, mark: "[1]"}
    mass_per_length_kg_per_m: {value: 1.35, unit: kg/m, mark: "[1]"}
    bending_stiffness_N_m2: {value: 195.0, unit: N m^2, mark: "[1]"}
  messenger_wire:
    tension_N: {value: 16000.0, unit: N, mark: "[1]"}
    mass_per_length_kg_per_m: {value: 1.08, unit: kg/m, mark: "[1]"}
    bending_stiffness_N_m2: {value: 131.7, unit: N m^2, mark: "[1]"}
  dropper_axial_rigidity_N: {value: 200000.0, unit: N, mark: "[1]", note: "stiffness EA/length, length from the static design"}
  dropper_slack: {value: true, unit: "-", mark: "[?]", note: "a wire dropper cannot push"}
  dropper_mass_per_length_kg_per_m: {value: 0.117, unit: kg/m, mark: "[1]", note: "half lumped at each clamp"}
  dropper_clamp_mass_contact_kg: {value: 0.165, unit: kg, mark: "[1]"}
  dropper_clamp_mass_messenger_kg: {value: 0.195, unit: kg, mark: "[1]"}
  messenger_support_stiffness_N_per_m: {value: 500000.0, unit: N/m, mark: "[1]"}
  steady_arm_stiffness_N_per_m: {value: 2673.58, unit: N/m, mark: "[1]"}
  steady_arm_mass_kg: {value: 0.0, unit: kg, mark: "[?]", note: "not in hand; massless as in the EN 50318 set"}
  steady_arms_hold_design_height:
    value: false
    unit: "-"
    mark: "[?]"
    note: >-
      static design: a steady (registration) arm is hinged and registers the wire sideways, so it
      carries no static vertical force; the contact wire hangs freely between the droppers either side
      of a support (~8 mm below the design height there). `true` holds it at the design height instead.
  rayleigh_alpha_per_s: {value: 0.0125, unit: 1/s, mark: "[?]", note: "not in hand; the EN 50318 values"}
  rayleigh_beta_s: {value: 1.0e-4, unit: s, mark: "[?]", note: "not in hand; the EN 50318 values"}
  gravity_m_per_s2: {value: 9.81, unit: m/s^2, mark: "[?]", note: "standard value"}
pantograph:
  masses_kg:
    value: [7.5, 9.0, 6.0]
    unit: kg
    mark: "[1]"
    note: >-
      listed as 6.0 / 9.0 / 7.5 kg with 160 / 15500 / 7000 N/m; read bottom to top [?] (160 N/m
      can only be the frame-to-ground spring), here head first: head, upper frame, lower frame
  stiffnesses_N_per_m: {value: [7000.0, 15500.0, 160.0], unit: N/m, mark: "[1]", note: "head-upper, upper-lower, lower-ground"}
  dampings_N_s_per_m:
    value: [0.0, 0.0, 70.0]
    unit: N s/m
    mark: "[?]"
    note: >-
      not in hand; the published DSA380 three-mass model's values [1] (0 / 0 / 70 N s/m, the damping
      in the lower frame where the damper sits)
  uplift:
    value: en50367_ac_upper
    unit: N
    mark: "[?]"
    note: "EN 50367 AC mean contact-force curve 0.00097 v^2 + 70 N [1], constant force on the lower frame"
  uplift_on: {value: lowest, unit: "-", mark: "[?]", note: "on the lower frame, as in the EN 50318 pantograph"}
analysis:
  central_spans: {value: 2, unit: "-", mark: "[?]", note: "as for EN 50318"}
  filter_cutoff_Hz: {value: 20.0, unit: Hz, mark: "[1]"}
  filter_order: {value: 4, unit: "-", mark: "[?]", note: "Butterworth order, zero phase"}
