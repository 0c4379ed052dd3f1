# Sobol' sensitivity and tolerance-uncertainty study of the J6H36-02-00 damper's F-x loop.
# Run: workbench run studies/j6h36_sobol.yaml        (report in reports/j6h36_sobol/)
kind: sensitivity
name: j6h36_sobol
description: >-
  Which manufacturing tolerances and operating conditions drive the J6H36-02-00 damper's force
  loop? Orifice diameters, inlet-hole pattern and shim thicknesses vary within their machining
  tolerances (assumed, typical workshop values), the oil temperature, entrained air and discharge
  coefficients within their operating range. Outputs are the loop figures at the paper's bench
  excitation (a = 24.619 mm) at three velocity amplitudes.
seed: 12345

design:
  base: J6H36-02-00          # built-in parameter set (workbench/damper/parameters/j6h36_02_00.yaml)
  flow_network: physical
  # Partial hole coverage: a drilled hole is covered progressively by the guide seat. The paper's
  # step law would make every output depend on the hole positions only in steps of the sample
  # spacing (0.08 mm at 2000 samples per cycle, comparable to the +-0.1 mm position tolerance).
  shielding: partial
solver: dynamic
chunk_size: 2048

# One cycle from rest at full compression (P = 0): a second cycle changes the outputs by < 0.25 %
# (checked at the extremes of T and eps0). 1000 samples per cycle is converged for the force and
# energy outputs (< 0.1 % against 4000) and, interpolated between samples, for the cushion onset
# (< 0.003 mm against 8000).
excitations:
  v005: {amplitude_m: 24.619e-3, velocity_amplitude_m_s: 0.05, samples_per_cycle: 1000}
  v010: {amplitude_m: 24.619e-3, velocity_amplitude_m_s: 0.10, samples_per_cycle: 1000}   # Fig. 8: 0.64 Hz
  v015: {amplitude_m: 24.619e-3, velocity_amplitude_m_s: 0.15, samples_per_cycle: 1000}
nominal_excitation: v010

parameters:
  # drilled orifices: normal about the drawing value, the tolerance at 3 sigma
  d0: {distribution: normal, tolerance: 0.02, unit: mm,
       provenance: "assumed: +-0.02 mm (3 sigma) for the 0.6 mm constant orifice (precision drill, reamed)"}
  d1: {distribution: normal, tolerance: 0.03, unit: mm,
       provenance: "assumed: +-0.03 mm (3 sigma) drill tolerance; one drill for all six inlet holes"}
  d2: {distribution: normal, tolerance: 0.03, unit: mm, provenance: "assumed: +-0.03 mm (3 sigma) drill tolerance"}
  d3: {distribution: normal, tolerance: 0.03, unit: mm, provenance: "assumed: +-0.03 mm (3 sigma) drill tolerance"}
  d4: {distribution: normal, tolerance: 0.03, unit: mm, provenance: "assumed: +-0.03 mm (3 sigma) drill tolerance"}
  # inlet-hole pattern: positional tolerances, uniform within the band
  s1:  {distribution: uniform, tolerance: 0.10, unit: mm,
        provenance: "assumed: +-0.10 mm stack-up of the rod length and the guide-seat position"}
  ds1: {distribution: uniform, tolerance: 0.05, unit: mm, provenance: "assumed: +-0.05 mm CNC hole-position tolerance"}
  ds2: {distribution: uniform, tolerance: 0.05, unit: mm, provenance: "assumed: +-0.05 mm CNC hole-position tolerance"}
  # shims: sheet thickness tolerance +-0.015 mm, inspected: normal at 2 sigma, truncated at the tolerance
  h1: {distribution: truncnormal, tolerance: 0.015, sigmas: 2, unit: mm, provenance: "assumed: +-0.015 mm shim-stock tolerance, inspected"}
  h2: {distribution: truncnormal, tolerance: 0.015, sigmas: 2, unit: mm, provenance: "assumed: +-0.015 mm shim-stock tolerance, inspected"}
  h3: {distribution: truncnormal, tolerance: 0.015, sigmas: 2, unit: mm, provenance: "assumed: +-0.015 mm shim-stock tolerance, inspected"}
  h4: {distribution: truncnormal, tolerance: 0.015, sigmas: 2, unit: mm, provenance: "assumed: +-0.015 mm shim-stock tolerance, inspected"}
  h5: {distribution: truncnormal, tolerance: 0.015, sigmas: 2, unit: mm, provenance: "assumed: +-0.015 mm shim-stock tolerance, inspected"}
  # operating conditions
  T:    {bounds: [20, 70], unit: degC, provenance: "assumed: oil temperature in service, 20-70 degC"}
  eps0: {distribution: loguniform, bounds: [0.01, 1.0], unit: "%",
         provenance: "assumed: entrained air 0.01-1 % (log-uniform: unknown within two decades)"}
  Cd1:  {distribution: uniform, relative_tolerance: 0.10, provenance: "assumed: +-10 % about Table 2's 0.72 (edge quality)"}
  Cd2:  {distribution: uniform, relative_tolerance: 0.10, provenance: "assumed: +-10 % about Table 2's 0.61"}

outputs:
  - peak_extension_force            # at every excitation: v005, v010, v015
  - open_holes_force@v010           # section a-b: resistance to a fast pantograph descent
  - cushion_onset_interpolated@v010   # where the cushion starts (between samples, not the sample grid)
  - compression_plateau@v010
  - energy_per_cycle@v010
  - envelope_violation              # against the target envelope below, at v010

# A target F-x envelope for the extension stroke (signed forces; null = unbounded):
# low force while the holes are open, a cushion of at least 20 kN over 14-18 mm, never above 35 kN.
envelopes:
  target:
    branch: extension
    x_unit: mm
    force_unit: kN
    points:
      - [-24.6, null, 1.0]
      - [  6.0, null, 1.0]
      - [ 12.0, null, 35.0]
      - [ 14.0, 20.0, 35.0]
      - [ 18.0, 20.0, 35.0]
      - [ 24.6, null, 35.0]

# Limits the nominal design meets; the study gives the probability that a damper built within the
# tolerances above, in the operating range above, does not.
limits:
  # a force limit only: at the paper's 0.1 m/s the nominal chamber pressure (38 MPa) is already above the
  # assumed 25 MPa rating, which the characteristic study reports
  - {output: peak_extension_force@v010, max: 38, unit: kN}
  - {output: open_holes_force@v010, max: 0.4, unit: kN}
  # as the redesign study's compression envelope (studies/j6h36_redesign.yaml): at least 150 N of damping
  # while raising, at most 700 N so that the raising is not slowed
  - {output: compression_plateau@v010, min: 0.15, max: 0.70, unit: kN}
  - {output: cushion_onset_interpolated@v010, min: 10.6, max: 11.0, unit: mm}

# Precision: the study ranks the parameters, and one threshold covers its eight outputs: every index
# to within +-0.3 (95 % bootstrap half-width). At N = 512 all half-widths are below 0.11 except
# envelope_violation's (0.26): that output is zero for at least three quarters of the samples (its
# 75 % quantile is 0), so its variance rests on few of them; its ranking (Cd1 0.92, T 0.37, d0 0.26,
# every other parameter below 0.01) holds at that precision. Halving a half-width takes four times N.
method:
  name: sobol
  N: 512                 # base samples: 512 x (17 + 2) = 9728 designs
  second_order: false
  bootstrap: 100
  conf_level: 0.95
  wide_interval: 0.3

uncertainty:
  quantiles: [0.05, 0.25, 0.5, 0.75, 0.95]
  histogram_bins: 30
  band: {bins: 80, quantiles: [0.05, 0.95]}
