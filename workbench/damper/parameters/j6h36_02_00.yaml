# J6H36-02-00 high-speed rail pantograph hydraulic damper: the reference parameter set.
# Values in SI units (temperatures in degC: only differences T - T0 enter the model).
# provenance: "Table 2" = the paper's Table 2; "sec. 2.2.5.2" = the paper's text;
#             "assumed: ..." = not in the paper, value and reason given here (docs/damper-model.md explains them).
name: J6H36-02-00
source: >-
  A new nonlinear displacement-dependent parametric model of a high-speed rail pantograph
  hydraulic damper (Table 2 and sec. 2.2.5.2); assumed values as in docs/damper-model.md.
parameters:
  D:       {value: 3.60e-2,  unit: m,      provenance: "Table 2", description: piston (bore) diameter}
  d:       {value: 1.58e-2,  unit: m,      provenance: "Table 2", description: rod diameter}
  s_a:     {value: 5.00e-2,  unit: m,      provenance: "Table 2", description: damper stroke}
  H:       {value: 1.20e-1,  unit: m,      provenance: "assumed: inner tube height; gives travel l = H - H_p = 105 mm >= s_a", description: inner tube height}
  H_p:     {value: 1.50e-2,  unit: m,      provenance: "assumed: piston height; travel l = 105 mm >= s_a", description: piston height}
  d0:      {value: 6.00e-4,  unit: m,      provenance: "Table 2", description: constant orifice in the inner tube}
  Cd1:     {value: 7.20e-1,  unit: "1",    provenance: "Table 2", description: discharge coefficient of the orifices}
  Cd2:     {value: 6.10e-1,  unit: "1",    provenance: "Table 2", description: discharge coefficient of the shim-stack valve}
  E:       {value: 2.00e11,  unit: Pa,     provenance: "Table 2", description: elastic modulus of the shim steel}
  nu:      {value: 3.00e-1,  unit: "1",    provenance: "Table 2", description: Poisson ratio of the shim steel}
  r0:      {value: 2.60e-3,  unit: m,      provenance: "Table 2", description: shim clamp (inner) radius}
  r1:      {value: 3.75e-3,  unit: m,      provenance: "Table 2", description: inner radius of the uniform-pressure annulus}
  r2:      {value: 6.50e-3,  unit: m,      provenance: "Table 2", description: outer radius of the uniform-pressure annulus}
  r_s:     {value: 8.00e-3,  unit: m,      provenance: "Table 2", description: shim outer radius}
  Ce:      {value: 3.153e-1, unit: "1",    provenance: "sec. 2.2.5.2 (mean of Table 1)", description: equivalent-pressure correction factor}
  Cw:      {value: 1.24e-9,  unit: m^4,    provenance: "assumed: Kirchhoff plate theory, uniform P over r0..r_s, clamped-free annulus (docs/damper-model.md)", description: shim deflection coefficient, eq. (17)}
  valve_max_lift: {value: .inf, unit: m, provenance: "assumed: no lift stop (the paper gives none; off by default)", description: lift limit of the shim stack}
  P0:      {value: 1.01e5,   unit: Pa,     provenance: "Table 2", description: atmospheric pressure}
  T:       {value: 45.0,     unit: degC,   provenance: "Table 2", description: oil temperature}
  T0:      {value: 20.0,     unit: degC,   provenance: "Table 2", description: reference oil temperature}
  eps0:    {value: 5.00e-4,  unit: "1",    provenance: "Table 2", description: entrained air ratio at P0, T0}
  mu0:     {value: 3.81e-2,  unit: Pa s,   provenance: "Table 2", description: dynamic viscosity at P0, T0}
  rho0:    {value: 8.75e2,   unit: kg/m^3, provenance: "Table 2", description: density at P0, T0}
  alpha_p: {value: 2.0e-8,   unit: 1/Pa,   provenance: "assumed: viscosity-pressure coefficient of mineral oil, typically 1.5-2.5e-8", description: viscosity-pressure coefficient}
  lambda_T: {value: 3.5e-2,  unit: 1/K,    provenance: "assumed: viscosity-temperature coefficient of a light damper oil near 20-45 degC", description: viscosity-temperature coefficient (the paper's lambda)}
  alpha_T: {value: 7.0e-4,   unit: 1/K,    provenance: "assumed: volumetric thermal expansion of mineral oil", description: thermal expansion coefficient}
  beta_e0: {value: 1.6e9,    unit: Pa,     provenance: "assumed: bulk modulus of air-free mineral oil", description: bulk modulus of pure oil}
  delta1:  {value: 1.0e-5,   unit: m,      provenance: "assumed: piston seal clearance", description: piston seal clearance}
  L:       {value: 1.0e-2,   unit: m,      provenance: "assumed: piston seal width", description: piston seal width}
  delta2:  {value: 1.0e-5,   unit: m,      provenance: "assumed: rod guide clearance", description: rod guide clearance}
  l_r:     {value: 1.5e-2,   unit: m,      provenance: "assumed: rod guide width (the paper's l)", description: rod seal width}
  delta3:  {value: 5.0e-6,   unit: m,      provenance: "assumed: inner-tube port restriction clearance", description: port restriction clearance}
  R1:      {value: 1.8e-2,   unit: m,      provenance: "assumed: inner radius of the port restriction", description: port restriction inner radius}
  R2:      {value: 2.1e-2,   unit: m,      provenance: "assumed: outer radius of the port restriction", description: port restriction outer radius}
  f_c:     {value: 50.0,     unit: N,      provenance: "assumed: seal friction", description: Coulomb friction force}
  # --- the two-chamber reading (docs/damper-model.md, "Two chambers"): check valves, relief, cavitation, rating.
  # None of these is in the paper; each is assumed, with its reason. Flows are linear in the pressure
  # above cracking (the opening law of a spring-loaded poppet past its cracking point), C1-smoothed
  # over p_transition so that the implicit step stays smooth.
  check_crack:  {value: 1.0e4,  unit: Pa,       provenance: "assumed: light return spring of a damper piston check valve, 0.01-0.05 MPa", description: cracking pressure of the piston check valve (bore chamber to annulus)}
  check_gain:   {value: 1.0e-8, unit: m^3/(s Pa), provenance: "assumed: about 20 mm^2 of open poppet area, 0.1 L/s per 10 kPa above cracking", description: flow gain of the piston check valve above its cracking pressure}
  foot_crack:   {value: 1.0e4,  unit: Pa,       provenance: "assumed: light return spring of a damper foot (refill) valve, 0.01-0.05 MPa", description: cracking pressure of the foot valve (reservoir to bore chamber)}
  foot_gain:    {value: 1.0e-8, unit: m^3/(s Pa), provenance: "assumed: same poppet size as the piston check valve", description: flow gain of the foot valve above its cracking pressure}
  relief_pressure: {value: .inf, unit: Pa,      provenance: "assumed: no relief valve (the paper shows none; off by default, set a cracking pressure to add one)", description: cracking pressure of a relief valve from each chamber to the reservoir}
  relief_gain:  {value: 1.0e-10, unit: m^3/(s Pa), provenance: "assumed: a relief valve that passes 0.1 L/s per 1 MPa above its setting", description: flow gain of the relief valve above its setting}
  vapour_pressure: {value: 3.0e3, unit: Pa,     provenance: "assumed: gas-release (pseudo-cavitation) floor of mineral oil with dissolved air, a few kPa absolute; the true vapour pressure is ~10 Pa", description: lowest absolute chamber pressure (cavitation floor)}
  p_transition: {value: 1.0e2,  unit: Pa,       provenance: "assumed: laminar-turbulent transition of the d0 orifice (Re ~ 10 at 45 degC is a drop of ~80 Pa)", description: pressure drop below which the orifice laws are smoothed (two-chamber model)}
  rated_pressure: {value: 2.5e7, unit: Pa,      provenance: "assumed: the 25 MPa nominal-pressure series of ISO 6022 hydraulic cylinders; the paper gives no rating", description: rated (maximum working) chamber pressure}
inlet_orifices:
  # The paper's pattern (eq. 12 as read in docs/damper-model.md): hole k is covered once x passes
  # (s_a/2 - s1) + offset_k, offsets {0, ds1, ds2, ds1+ds2, 2 ds2, ds1+2 ds2}.
  pattern:
    s1:  {value: 2.10e-2, unit: m, provenance: "Table 2", description: first inlet hole to the extended end}
    ds1: {value: 1.40e-3, unit: m, provenance: "Table 2", description: spacing of the two holes of a pair}
    ds2: {value: 3.20e-3, unit: m, provenance: "Table 2", description: spacing of the pairs}
    pairs: 3
  diameter: {symbol: d1, value: 1.10e-3, unit: m, provenance: "Table 2", description: inlet orifice diameter}
outlet_orifices:
  # 2 x d2, 2 x d3, 1 x d4 (sec. 2.2.4, eq. 13)
  - {symbol: d2, count: 2, value: 1.20e-3, unit: m, provenance: "Table 2"}
  - {symbol: d3, count: 2, value: 1.10e-3, unit: m, provenance: "Table 2"}
  - {symbol: d4, count: 1, value: 1.10e-3, unit: m, provenance: "Table 2"}
shim_stack:
  thicknesses: {symbols: [h1, h2, h3, h4, h5], value: [5.0e-4, 5.0e-4, 5.0e-4, 5.0e-4, 5.0e-4], unit: m, provenance: "Table 2"}
