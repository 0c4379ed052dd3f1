# A representative high-speed single-arm pantograph around the J6H36-02-00 damper: the shipped
# default installation file (keys, units and ranges: docs/installation-file.md).
# SI units except where the unit says deg (converted to rad on loading) or km/h.
# provenance: "published: ..." = a published figure (source named);
#             "derived: ..."   = computed from other values here or from published data (how);
#             "assumed: ..."   = an engineering choice with its reason (no source in hand).
# Nothing here was adjusted to make a claim of the paper come true: the values were fixed before
# the comparison was run (see the study report for what follows from them).
file: pantograph_installation
name: DSA-representative
source: >-
  Three-mass data and aerodynamic uplift of a DSA380 and the EN 50318 reference catenary as
  published (listed in docs/en50318-reference.md); frame geometry and link masses chosen from the physics of a
  single-arm pantograph (documented per value); damper data from workbench/damper.
parameters:
  # --- frame geometry (origin at the lower-arm pivot on the base frame, x forward, z up) -------
  lower_arm_length:       {value: 1.70, unit: m, provenance: "assumed: lower arm of a 2.4 m-travel single-arm pantograph (high-speed pantographs have 1.6-1.8 m lower arms)", description: pivot to elbow}
  upper_arm_length:       {value: 1.95, unit: m, provenance: "assumed: upper arm slightly longer than the lower arm, as on single-arm pantographs, so the folded frame is flat", description: elbow to the head-suspension joint}
  housed_lower_arm_angle: {value: 3.0, unit: deg, provenance: "assumed: folded frame, arms nearly horizontal", description: lower-arm angle above horizontal in the housed position}
  housed_upper_arm_angle: {value: 5.0, unit: deg, provenance: "assumed: folded frame; fixes the vertical guidance line x_B = L1 cos(theta_h) - L2 cos(phi_h)", description: upper-arm angle above horizontal in the housed position}
  max_extension_height:   {value: 2.40, unit: m, provenance: "assumed: head travel housed -> top of range 2.4 m (docs/pantograph.md: 2-3 m; TSI/EN 50206-1 ask for a working range of about 2 m)", description: head height above housed at the top of the range}
  working_height:         {value: 1.20, unit: m, provenance: "assumed: unloaded contact wire at the middle of the head travel; no published nominal value in hand (the study reports the sensitivity)", description: unloaded contact-wire height above the housed head position}
  # --- link masses (the generalised inertia at the working height, ~17 kg at the head, is close to the 18.9 kg sum of the DSA380 three-mass model) ---
  lower_arm_mass:         {value: 22.0, unit: kg, provenance: "assumed: welded steel tube frame with its shaft, ~1/5 of a ~110 kg high-speed pantograph", description: lower arm (slender rod)}
  lower_arm_cg_ratio:     {value: 0.50, unit: "1", provenance: "assumed: uniform arm", description: centre of mass from the pivot / lower_arm_length}
  upper_arm_mass:         {value: 10.0, unit: kg, provenance: "assumed: aluminium tube frame tapering towards the head", description: upper arm (slender rod)}
  upper_arm_cg_ratio:     {value: 0.45, unit: "1", provenance: "assumed: tapering arm, centre of mass nearer the elbow", description: centre of mass from the elbow / upper_arm_length}
  head_mass:              {value: 9.0, unit: kg, provenance: "assumed: collector head with its suspension (the DSA380 head alone is 7.12 kg in the three-mass model)", description: "head, translating with the head-suspension joint"}
  elbow_mass:             {value: 1.5, unit: kg, provenance: "assumed: elbow joint and half of the coupling (guide) rod, lumped at the elbow", description: point mass at the elbow}
  # --- damper mounting: base frame to a crank on the lower-arm shaft ---------------------------
  damper_base_x:          {value: -0.32, unit: m, provenance: "assumed: damper lying along the base frame behind the pivot (a ~0.3 m eye-to-eye damper)", description: "base attachment point, x"}
  damper_base_z:          {value: 0.0, unit: m, provenance: "assumed: at the pivot height", description: "base attachment point, z"}
  damper_crank_radius:    {value: 0.0621, unit: m, provenance: "derived: sized so the 50 mm stroke spans the 2.4 m head travel with 1 mm to spare at each end (frame.size_damper_crank)", description: crank radius of the lower-arm attachment}
  damper_crank_angle:     {value: 75.4, unit: deg, provenance: "derived: crank perpendicular to the damper at mid-travel (most stroke per angle, flattest lever ratio)", description: crank angle ahead of the lower arm}
  damper_stroke:          {value: 5.0e-2, unit: m, provenance: "published: s_a of J6H36-02-00 (the paper's Table 2); the mounting is laid out for it", description: damper stroke the frame is laid out for}
  damper_housed_margin:   {value: 1.0e-3, unit: m, provenance: "assumed: the housed frame rests on its buffers 1 mm short of the damper's full extension (the damper is no end stop)", description: s_a/2 - x in the housed position; fixes the mid-stroke length}
  # --- raising actuator: air bellows acting through a cam on the lower-arm shaft ----------------
  static_contact_force:   {value: 70.0, unit: N, provenance: "published: static uplift 70 N (DSA380 three-mass model, docs/en50318-reference.md), the usual static setting (docs/pantograph.md)", description: static contact force with the bellows at its set pressure}
  # --- pneumatic drive (workbench/pantograph/pneumatic.py): bellows, valve plate, automatic dropping device ---
  bellows_set_pressure:   {value: 3.5e5, unit: Pa, provenance: "assumed [?]: gauge pressure of the valve plate's precision regulator; single-arm pantograph bellows work at 3-5 bar (the range of manufacturers' data; no datasheet of this drive in hand: check against the drive fitted); with the ideal cam it only scales the bellows volume change", description: gauge bellows pressure that gives the static contact force (the regulator's set pressure)}
  bellows_dead_volume:    {value: 1.5e-3, unit: m^3, provenance: "assumed: a folded rolling-lobe bellows of ~0.015 m^2 effective area and ~70 mm housed height (1.0 l) plus ~0.5 l of pipe from the valve plate", description: air volume in the housed position}
  bellows_effective_area: {value: 1.5e-2, unit: m^2, provenance: "assumed: a bellows of ~140 mm effective diameter; with the ideal cam it fixes only the cam's lever arm and the bellows stroke (~0.13 m over the 2.4 m travel at the set pressure), not the dynamics", description: effective area A_e}
  raising_throttle_conductance: {value: 2.82e-9, unit: m^3/(s Pa), provenance: "derived: a 1.5 mm raising throttle, Cd 0.8: C = Cd (pi d^2/4) sqrt(gamma/(R T0)) (2/(gamma+1))^((gamma+1)/(2(gamma-1))) / rho0 = 0.28 dm^3/(s bar); diameter assumed for a raising in the 5-8 s of metro drives (docs/pantograph.md; EN 50206-1 leaves the raising time to be declared [?])", description: ISO 6358 sonic conductance of the valve plate's raising throttle}
  lowering_throttle_conductance: {value: 5.01e-9, unit: m^3/(s Pa), provenance: "derived: a 2.0 mm lowering throttle, Cd 0.8 (as above) = 0.50 dm^3/(s bar); diameter assumed so that a normal lowering takes a few seconds, as main-line drives do (docs/pantograph.md)", description: ISO 6358 sonic conductance of the valve plate's lowering (exhaust) throttle}
  quick_exhaust_conductance: {value: 5.0e-8, unit: m^3/(s Pa), provenance: "assumed [?]: the automatic dropping device's quick-exhaust valve, G 3/8 size, ~5 dm^3/(s bar) (catalogue figures of that size 3-8 dm^3/(s bar); no datasheet in hand: check against the valve fitted); opened in parallel with the lowering throttle", description: ISO 6358 sonic conductance of the ADD's quick exhaust}
  throttle_critical_ratio: {value: 0.5, unit: "1", provenance: "assumed: ISO 6358 critical pressure ratio b of small sharp-edged throttles (measured 0.3-0.5; 0.528 for an ideal nozzle)", description: b of every throttle}
  polytropic_exponent:    {value: 1.2, unit: "1", provenance: "assumed: between isothermal (1.0, slow processes with the rubber wall exchanging heat) and adiabatic (1.4); the usual middle value for pneumatic actuators", description: n in p V^n = const for the bellows air}
  atmospheric_pressure:   {value: 101325.0, unit: Pa, provenance: "published: ISO 2533 standard atmosphere at sea level", description: "p_atm, exhaust back-pressure"}
  air_gas_constant:       {value: 287.05, unit: J/(kg K), provenance: "published: specific gas constant of dry air", description: R}
  air_temperature:        {value: 293.15, unit: K, provenance: "assumed: supply and bellows air at 20 degC (the throttle law's reference temperature)", description: T of the air in the polytropic law and upstream of the throttles}
  air_reference_density:  {value: 1.185, unit: kg/m^3, provenance: "published: ISO 6358 / ISO 8778 standard reference atmosphere (20 degC, 100 kPa, 65 % RH)", description: rho0 of the sonic conductance}
  air_reference_temperature: {value: 293.15, unit: K, provenance: "published: ISO 6358 / ISO 8778 reference temperature", description: T0 of the sonic conductance}
  # --- housed-position buffer (rubber stops; stiffness and damping referred to the head height) ---
  buffer_stiffness:       {value: 5.0e4, unit: N/m, provenance: "assumed: rubber stops that sag ~5 mm at the head under the frame's weight", description: one-sided stiffness at the head}
  buffer_damping:         {value: 9.7e2, unit: N s/m, provenance: "derived: damping ratio 0.5 with the ~19 kg housed generalised inertia", description: one-sided damping at the head}
  buffer_damping_ramp:    {value: 1.0e-3, unit: m, provenance: "assumed: regularisation; the damping builds up over the first mm of the ~5 mm static sag so the buffer force starts from zero", description: penetration over which the buffer damping builds up}
  # --- contact with the catenary ----------------------------------------------------------------
  head_stiffness:         {value: 9430.0, unit: N/m, provenance: "published: DSA380 head suspension, three-mass model (docs/en50318-reference.md)", description: head to upper frame; the contact compliance of the one-DOF frame}
  catenary_stiffness:     {value: 3000.0, unit: N/m, provenance: "derived: EN 50318 catenary; string estimate 4(Tc+Tm)/L = 2.4 kN/m mid-span, FE statics of the same catenary ~2.1 kN/m mid-span and ~4.0 kN/m at the supports -> mean k0", description: mean contact-point stiffness k0}
  catenary_span_variation: {value: 0.30, unit: "1", provenance: "derived: (k_support - k_mid)/(k_support + k_mid) from the same FE statics (4.0 and 2.1 kN/m)", description: a in k = k0 (1 + a cos(2 pi s/L) + b cos(2 pi (s - s_d)/L_d))}
  catenary_dropper_variation: {value: 0.05, unit: "1", provenance: "derived: local stiffening of 5-20 % of k0 at the droppers in the same FE statics; the lower end taken", description: "b, dropper-period ripple"}
  span_length:            {value: 60.0, unit: m, provenance: "published: EN 50318 reference catenary (docs/en50318-reference.md)", description: L}
  dropper_spacing:        {value: 6.5, unit: m, provenance: "published: EN 50318 droppers 10.5..49.5 m at 6.5 m spacing", description: L_d}
  dropper_phase:          {value: 4.0, unit: m, provenance: "derived: puts the ripple peaks on the EN 50318 droppers at 10.5, 17, ..., 49.5 m", description: s_d}
  contact_wire_impedance: {value: 328.6, unit: N s/m, provenance: "derived: point impedance 2 sqrt(T rho) of the EN 50318 contact wire (20 kN, 1.35 kg/m); a string has no lumped mass at a point: it resists a sudden push as a dashpot", description: damping of the contact point when raising and lowering (wire at rest)}
  # --- operation: the DSA380 three-mass model (lower-frame damping replaced by the damper) -------
  op_head_mass:           {value: 7.12, unit: kg, provenance: "published: DSA380 three-mass model", description: m1}
  op_head_damping:        {value: 0.0, unit: N s/m, provenance: "published: DSA380 three-mass model", description: c1}
  op_upper_frame_mass:    {value: 6.0, unit: kg, provenance: "published: DSA380 three-mass model", description: m2}
  op_upper_frame_stiffness: {value: 14100.0, unit: N/m, provenance: "published: DSA380 three-mass model", description: k2 (upper to lower frame)}
  op_upper_frame_damping: {value: 0.0, unit: N s/m, provenance: "published: DSA380 three-mass model", description: c2}
  op_lower_frame_mass:    {value: 5.8, unit: kg, provenance: "published: DSA380 three-mass model", description: m3}
  op_lower_frame_stiffness: {value: 0.1, unit: N/m, provenance: "published: DSA380 three-mass model", description: k3 (lower frame to base)}
  op_published_lower_frame_damping: {value: 70.0, unit: N s/m, provenance: "published: DSA380 three-mass model; replaced by the damper through the lever ratio (kept for comparison)", description: c3}
  aero_c2:                {value: 0.00095, unit: N/(km/h)^2, provenance: "published: DSA380 aerodynamic uplift 0.00095 v^2 + 0.0017 v - 0.2 (v in km/h)", description: "aerodynamic uplift, quadratic coefficient"}
  aero_c1:                {value: 0.0017, unit: N/(km/h), provenance: "published: as above", description: "aerodynamic uplift, linear coefficient"}
  aero_c0:                {value: -0.2, unit: N, provenance: "published: as above", description: "aerodynamic uplift, constant"}
  # --- requirements and figure definitions --------------------------------------------------------
  clearance_distance:     {value: 0.20, unit: m, provenance: "assumed [?]: 200 mm counted as 'clear of the wire', between the dynamic (150 mm) and static (270 mm) electrical air clearances for 25 kV AC of EN 50119 (not checked against the standard's text: check them for the line)", description: head-to-wire distance that counts as clear}
  clear_time_requirement: {value: 3.0, unit: s, provenance: "assumed [?]: the common 'clear of the wire within 3 s' requirement (docs/pantograph.md); the TSI LOC&PAS asks a lowering to the insulating distance in 3 s (not checked against the TSI's text: check it for the vehicle)", description: requirement on the clear time}
  settle_band:            {value: 0.10, unit: "1", provenance: "assumed: +-10 % of the static contact force, a common tolerance on a steady force (a wider band gives a shorter settle time)", description: "raising settle band, relative"}
  impact_window:          {value: 0.5, unit: s, provenance: "assumed: first impact and its rebounds are over within 0.5 s of first contact", description: window after first contact for the impact force}
  settle_hold_time:       {value: 1.0, unit: s, provenance: "assumed: the force counts as settled once it stays in the band 1 s, several periods of the head's contact modes", description: time in the settle band that counts as settled}
  raising_speed_span_low: {value: 0.25, unit: "1", provenance: "assumed: the middle half of the rise, clear of the start and of the contact", description: raising speed measured from this fraction of the working height}
  raising_speed_span_high: {value: 0.75, unit: "1", provenance: "assumed: the middle half of the rise, clear of the start and of the contact", description: raising speed measured up to this fraction of the working height}
  gravity:                {value: 9.81, unit: m/s^2, provenance: "published: standard gravity (rounded)", description: g}
