# proposal P2 of study j6h36_redesign, trial 1001
name: j6h36_redesign P2
source: proposal P2 of study j6h36_redesign, trial 1001
parameters:
  D: {value: 0.036, unit: m, provenance: Table 2, description: piston (bore) diameter}
  d: {value: 0.0158, unit: m, provenance: Table 2, description: rod diameter}
  s_a: {value: 0.05, unit: m, provenance: Table 2, description: damper stroke}
  H: {value: 0.12, unit: m, provenance: 'assumed: inner tube height; gives travel l = H - H_p = 105 mm >= s_a', description: inner tube height}
  H_p: {value: 0.015, unit: m, provenance: 'assumed: piston height; travel l = 105 mm >= s_a', description: piston height}
  d0: {value: 0.00069, unit: m, provenance: 'proposal P2 of study j6h36_redesign, trial 1001; rounded to the 0.01 mm grid', description: constant orifice in the inner tube}
  Cd1: {value: 0.72, unit: '1', provenance: Table 2, description: discharge coefficient of the orifices}
  Cd2: {value: 0.61, unit: '1', provenance: Table 2, description: discharge coefficient of the shim-stack valve}
  E: {value: 200000000000.0, unit: Pa, provenance: Table 2, description: elastic modulus of the shim steel}
  nu: {value: 0.3, unit: '1', provenance: Table 2, description: Poisson ratio of the shim steel}
  r0: {value: 0.0026, unit: m, provenance: Table 2, description: shim clamp (inner) radius}
  r1: {value: 0.00375, unit: m, provenance: Table 2, description: inner radius of the uniform-pressure annulus}
  r2: {value: 0.0065, unit: m, provenance: Table 2, description: outer radius of the uniform-pressure annulus}
  r_s: {value: 0.008, unit: m, provenance: Table 2, description: shim outer radius}
  Ce: {value: 0.3153, unit: '1', provenance: sec. 2.2.5.2 (mean of Table 1), description: equivalent-pressure correction factor}
  Cw: {value: 1.24e-09, unit: m^4, provenance: 'assumed: Kirchhoff plate theory, uniform P over r0..r_s, clamped-free annulus (docs/damper-model.md)', description: shim deflection coefficient}
  valve_max_lift: {value: .inf, unit: m, provenance: 'assumed: no lift stop (the paper gives none; off by default)', description: lift limit of the shim stack}
  P0: {value: 101000.0, unit: Pa, provenance: Table 2, description: atmospheric pressure}
  T: {value: 45.0, unit: degC, provenance: Table 2, description: oil temperature}
  T0: {value: 20.0, unit: degC, provenance: Table 2, description: reference oil temperature}
  eps0: {value: 0.0005, unit: '1', provenance: Table 2, description: entrained air ratio at P0}
  mu0: {value: 0.0381, unit: Pa s, provenance: Table 2, description: dynamic viscosity at P0}
  rho0: {value: 875.0, unit: kg/m^3, provenance: Table 2, description: density at P0}
  alpha_p: {value: 2.0e-08, unit: 1/Pa, provenance: 'assumed: viscosity-pressure coefficient of mineral oil, typically 1.5-2.5e-8', description: viscosity-pressure coefficient}
  lambda_T: {value: 0.035, unit: 1/K, provenance: 'assumed: viscosity-temperature coefficient of a light damper oil near 20-45 degC', description: viscosity-temperature coefficient (the paper's lambda)}
  alpha_T: {value: 0.0007, unit: 1/K, provenance: 'assumed: volumetric thermal expansion of mineral oil', description: thermal expansion coefficient}
  beta_e0: {value: 1600000000.0, unit: Pa, provenance: 'assumed: bulk modulus of air-free mineral oil', description: bulk modulus of pure oil}
  delta1: {value: 1.0e-05, unit: m, provenance: 'assumed: piston seal clearance', description: piston seal clearance}
  L: {value: 0.01, unit: m, provenance: 'assumed: piston seal width', description: piston seal width}
  delta2: {value: 1.0e-05, unit: m, provenance: 'assumed: rod guide clearance', description: rod guide clearance}
  l_r: {value: 0.015, unit: m, provenance: 'assumed: rod guide width (the paper''s l)', description: rod seal width}
  delta3: {value: 5.0e-06, unit: m, provenance: 'assumed: inner-tube port restriction clearance', description: port restriction clearance}
  R1: {value: 0.018, unit: m, provenance: 'assumed: inner radius of the port restriction', description: port restriction inner radius}
  R2: {value: 0.021, unit: m, provenance: 'assumed: outer radius of the port restriction', description: port restriction outer radius}
  f_c: {value: 50.0, unit: N, provenance: 'assumed: seal friction', description: Coulomb friction force}
  check_crack: {value: 10000.0, unit: Pa, provenance: 'assumed: light return spring of a damper piston check valve, 0.01-0.05 MPa', description: cracking pressure of the piston check valve (bore chamber
      to annulus)}
  check_gain: {value: 1.0e-08, unit: m^3/(s Pa), provenance: 'assumed: about 20 mm^2 of open poppet area, 0.1 L/s per 10 kPa above cracking', description: flow gain of the piston check valve above its cracking
      pressure}
  foot_crack: {value: 10000.0, unit: Pa, provenance: 'assumed: light return spring of a damper foot (refill) valve, 0.01-0.05 MPa', description: cracking pressure of the foot valve (reservoir to bore chamber)}
  foot_gain: {value: 1.0e-08, unit: m^3/(s Pa), provenance: 'assumed: same poppet size as the piston check valve', description: flow gain of the foot valve above its cracking pressure}
  relief_pressure: {value: .inf, unit: Pa, provenance: 'assumed: no relief valve (the paper shows none; off by default, set a cracking pressure to add one)', description: cracking pressure of a relief valve
      from each chamber to the reservoir}
  relief_gain: {value: 1.0e-10, unit: m^3/(s Pa), provenance: 'assumed: a relief valve that passes 0.1 L/s per 1 MPa above its setting', description: flow gain of the relief valve above its setting}
  vapour_pressure: {value: 3000.0, unit: Pa, provenance: 'assumed: gas-release (pseudo-cavitation) floor of mineral oil with dissolved air, a few kPa absolute; the true vapour pressure is ~10 Pa', description: lowest
      absolute chamber pressure (cavitation floor)}
  p_transition: {value: 100.0, unit: Pa, provenance: 'assumed: laminar-turbulent transition of the d0 orifice (Re ~ 10 at 45 degC is a drop of ~80 Pa)', description: pressure drop below which the orifice
      laws are smoothed (two-chamber model)}
  rated_pressure: {value: 25000000.0, unit: Pa, provenance: 'assumed: the 25 MPa nominal-pressure series of ISO 6022 hydraulic cylinders; the paper gives no rating', description: rated (maximum working)
      chamber pressure}
inlet_orifices:
  positions:
    value: [0.0065, 0.0101, 0.014699999999999998]
    unit: m
    provenance: proposal P2 of study j6h36_redesign, trial 1001; rounded to the 0.1 mm grid
    description: displacement at which each inlet hole is covered
  diameter:
    symbol: d1
    value: [0.0011, 0.0011, 0.0005]
    unit: m
    provenance: proposal P2 of study j6h36_redesign, trial 1001; rounded to the 0.05 mm grid
    description: inlet orifice diameter of each hole
outlet_orifices:
- {symbol: d2, count: 2, value: 0.0012, unit: m, provenance: Table 2}
- {symbol: d3, count: 2, value: 0.0011, unit: m, provenance: Table 2}
- {symbol: d4, count: 1, value: 0.0011, unit: m, provenance: Table 2}
shim_stack:
  thicknesses:
    symbols: [h1, h2, h3, h4, h5]
    value: [0.0005, 0.0005, 0.0005, 0.0005, 0.0005]
    unit: m
    provenance: Table 2
