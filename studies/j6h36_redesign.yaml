# Redesign of the J6H36-02-00 damper: a softer extension cushion that still brakes.
# Run:    workbench run studies/j6h36_redesign.yaml            ->  reports/j6h36_redesign/
# Resume: the same command (the optuna journal runs/j6h36_redesign.journal keeps every trial)
# Join:   workbench worker studies/j6h36_redesign.yaml --trials 500   (another process or machine)
# Watch:  optuna-dashboard runs/j6h36_redesign.journal
#
# The target (studies/data/j6h36_redesign_envelope.csv), at the nominal bench excitation
# (24.619 mm, 0.1 m/s, 45 degC), and why:
# - fast fall, x <= 4 mm: F <= 1 kN. Through a lever ratio of order 1/50 that is <= 20 N at the
#   head, a small part of the weight of the moving frame referred to the head (~100-150 N): the
#   head falls nearly freely at first, which keeps the lowering short. The baseline (0.33 kN)
#   meets it.
# - cushion, 13 <= x <= 21 mm: 8 kN <= F <= 20 kN. The lower bound is about the weight of the
#   moving frame referred to the damper (100-150 N x 50 = 5-7.5 kN) with a margin: below it the
#   damper only slows the fall's acceleration and does not brake. The upper bound of 20 kN (about
#   24 MPa in the annulus) is 37 % below the baseline's dynamic peak (31.8 kN at 16 mm, 38.7 MPa):
#   lower pin and frame loads, a lower deceleration peak, and the same braking spread over a
#   longer stroke, i.e. a flatter (closer to ideal constant-force) cushion.
#   The baseline violates this: its force is 6 kN at 12 mm and 27-32 kN between 14 and 19 mm.
# - transition 4 -> 10 mm: the upper bound rises to 20 kN; 21 -> 24 mm: the lower bound falls to
#   zero as the bench velocity goes to zero at the end of the stroke.
# - compression, |x| <= 15 mm (|v| >= 0.077 m/s): -700 N <= F <= -150 N: at least 150 N of
#   damping while raising (softens the strike on the wire), at most 700 N so that the raising is
#   not slowed (the baseline's 0.23-0.33 kN plateau meets it).
kind: optimize
name: j6h36_redesign
description: >-
  Soften the J6H36-02-00 extension cushion (peak <= 20 kN instead of 31.8 kN) while it still
  brakes (>= 8 kN over 13-21 mm), robustly over oil temperature and entrained air, with a
  manufacturing yield a workshop can sign (>= 95 % at the stated tolerances), and shorten the
  pantograph's lowering time.
seed: 20240611
design:
  base: J6H36-02-00
variables:                     # SI units; steps are the standard grids
  d0:             {low: 0.40e-3, high: 1.00e-3, step: 0.01e-3}     # reamed: reamers come in 0.01 mm steps
  inlet_count:    {low: 3, high: 8}
  inlet_first:    {low: -2.0e-3, high: 14.0e-3, step: 0.1e-3}      # x at which the first hole is covered
  inlet_gap:      {low: 0.5e-3, high: 5.0e-3, step: 0.1e-3, each: true}   # centre spacing to the next hole
  inlet_diameter: {low: 0.50e-3, high: 1.60e-3, step: 0.05e-3, each: true}
  shim_count:     {low: 2, high: 6}
  shim_thickness: {choices: [1.0e-4, 1.5e-4, 2.0e-4, 2.5e-4, 3.0e-4, 4.0e-4, 5.0e-4], each: true}  # shim stock
excitations:                   # the proposals' resolution: the sign-off (envelopes, limits, yield, tolerances) is here
  v010: {amplitude_m: 0.024619, velocity_amplitude_m_s: 0.1, cycles: 1, samples_per_cycle: 2000}
  # one cycle: starting at full compression with P = 0 the first is already periodic (measured: the
  # baseline's and P1's violations, peaks, plateau and pressure agree with two cycles to 1e-4)
envelopes:
  - {name: extension_v010, excitation: v010, branch: extension, csv: data/j6h36_redesign_envelope.csv}
  - {name: compression_v010, excitation: v010, branch: compression, csv: data/j6h36_redesign_envelope.csv}
robust:
  conditions:                  # the first is the nominal condition
    - {T: 45.0, eps0: 5.0e-4}  # Fig. 8: 45 degC, 0.05 % air
    - {T: 20.0}                # cold oil
    - {T: 70.0}                # hot oil
    - {eps0: 5.0e-3}           # aerated oil, 0.5 % air
objectives:
  - {output: envelope_violation, robust: worst}      # RMS force outside the envelopes [N], worst condition
  - {output: yield, direction: maximize}             # manufacturing-tolerance yield [1] (tolerances below)
  - {output: lowering_time}                          # pantograph model, nominal condition [s]
constraints:
  ligament_min_m: 0.5e-3       # wall between hole edges within a row
  ligament_rows: 2             # holes drilled in two rows, taken in turn (the paper's pairs)
  stroke_clearance_m: 0.0      # hole edges inside the stroke
  # Chamber pressure: 35 MPa, not the design's rated_pressure (25 MPa, the rating the other studies and
  # the default `rated` use). That rating is an assumption (ISO 6022's 25 MPa series; the paper gives
  # none), and the paper's own bench test ran this damper at 38 MPa. At 25 MPa the search finds no
  # drawing a workshop can sign (measured, 2,000 trials: the best yield estimate is 94 % on 32 copies,
  # below the 95 % sign-off): the 20 kN cushion cap is already ~24 MPa and the tolerances push copies
  # over it. Whether the redesign can be signed at 25 MPa is a question for the damper's real rating:
  # set `max_chamber_pressure_Pa: rated` once it is known. The report says the limit differs.
  max_chamber_pressure_Pa: 3.5e7
  shim_stress_allowable_Pa: 6.0e8   # assumed: ~0.4 x Rm of a 1500 MPa spring-steel shim (fatigue)
  working_point_clearance_m: 0.5e-3   # no inlet-hole edge within 0.5 mm of the damper's x at working
                                      # height: the damping in operation stays that of the baseline
  limits:
    - {output: peak_compression_force, excitation: v010, max: 700.0}
    - {output: compression_plateau, excitation: v010, min: 150.0}
    - {output: touchdown_velocity, max: baseline}   # no harder landing than the baseline: a pantograph
    #   lowering per trial and condition; the search's yield judges copies on the damper's criteria, the
    #   sign-off yield counts this limit on every copy too
search:
  sampler: auto                # NSGA-II for two objectives (TPE for one)
  trials: 1000                 # the sampler's budget; the local stage below then refines its best families
  batch_size: 50
  population_size: 50
  crossover: sbx               # children near their parents' values: NSGA-II's default (uniform) crossover only
  #   swaps values, so d0 and the holes are never moved a grid step towards the middle of their window; with
  #   it the best drawings of three runs of this search sat on the edge of their d0 window (yield 52-53 %,
  #   measured); with SBX the sampler alone signed off from 2 of 5 seeds (measured, 2,000 trials): where it
  #   ends decides, hence the local stage below
  solver: dynamic              # the quasi-static solver misses the compressibility lag (peaks 42 vs 32 kN)
  samples_per_cycle: 250       # peak force within 1.7 % of 2000 samples per cycle; proposals re-run at 2000
  cycles: 1                    # starting at full compression with P = 0, the first cycle is already periodic
  storage: null                # default runs/j6h36_redesign.journal; or any optuna storage URL
  convex_seed: {enabled: true, envelope: extension_v010, l1_weight: 1.0e-3, storage_term: true}
  # The local stage (workbench.optimization.refine): a pattern search at the proposals' resolution from the
  # 3 best distinct families of the sampler's trials, each drawing scored on 32 common manufactured copies
  # (their margins to every envelope under every condition and to every limit) by their smoothed yield (a
  # kernel estimate of the share of copies inside; the lower-tail mean of the margins it replaced judged a
  # drawing by its worst copies, not by how many pass), the copies' tolerance-centring moves
  # tried with the grid neighbours; a round whose best does not sign off polishes its best drawing near the
  # sign-off on 64 copies simulated at the proposals' resolution (at the search's, 32 copies misjudge the
  # copies near a bound: 95 % there, 90 % at the sign-off, measured on the stiff target); a round ends when every
  # family has stalled or 450 drawings were scored, its best goes to the sequential sign-off, and while
  # nothing signs off the next round starts from the next families (the best one goes on if it was still
  # gaining when the round's drawings ran out), at most 10 rounds (the stated cap; the report says which
  # ended the run). From seed 7 the sampler ends 143 N outside the envelope after 1,000 trials; the stage
  # (without the going-on rule) signed off in round 3 (98.8 %, 97.5-99.5 % on 512 copies; measured):
  # rounds 1 and 2 stalled on families whose d0 window at 70 degC is narrower than the reamed tolerance
  # (50 % of the copies below the cushion floor), which is why the stage restarts from other families
  # rather than spending more on a stalled one. Over seeds 1-10 with the lower-tail mean as the score, with at
  # most 5 rounds it signed off from 5 (the others ended at the cap at 52.9-94.3 %); with 10, from 8 of 10:
  # seeds 1 and 4 ended at the cap, at 94.2 % (93.4-94.9 % on 4,096 copies) and 52.9 %. With the smoothed
  # yield and the polish, seed 1 signs off (98.2 %) and seed 4 still ends at the cap, at 73.1 % (69.0-76.7 %):
  # over 256 copies of its best family the cushion margins follow d0 (correlation +0.65 at 20 degC, -0.59 at
  # 70 degC; every other tolerance below 0.12), whose reamer grid (0.01 mm, 1.5 standard deviations of its
  # tolerance) cannot centre the copies between the 20 degC cap and the 70 degC floor (measured:
  # benchmarks/results/redesign_seeds_shipped*.md, benchmarks/bench_redesign_seeds.py). The shipped seed
  # signs off in round 1.
  local: {enabled: true, incumbents: 3, copies: 32, tail: 0.05, first_step: 2, max_evaluations: 450, max_rounds: 10}
proposals:
  count: 3
  candidates: 40               # the best 40 distinct drawings of the search are checked at the proposals'
                               # resolution (cheap: one simulation per condition) and, if they meet it, simplified
  violation_tolerance_N: 1.0
  importance: {enabled: true, max_trials: 800, evaluator: ped_anova}
pantograph:
  compare: true                # the pantograph figures of the baseline and every proposal in the sign-off
  # lowering_metrics' default: a normal lowering through the valve plate's lowering throttle (the
  # pneumatic drive); `options: {exhaust: quick_exhaust}` would judge the automatic dropping device
# Why d0 is reamed: with a drilled d0 (uniform +-0.03 mm on the 0.05 mm drill grid) this search's best
# proposal reached a yield of 68 % (1,024 copies at the search's resolution; 62 % at the search's 32), and halving the d0
# tolerance only brings it to 88 %. The copies that fail have d0 more than ~0.012 mm over size: their
# cushion at 70 degC drops below the 8 kN floor. The d0 window that meets the envelope under every
# condition is ~0.04 mm wide, narrower than a drilled hole's 0.06 mm band. Reamed (+-0.02 mm at 3 sigma,
# the j6h36_sobol assumption) on the 0.01 mm reamer grid, the search finds designs with a yield above
# 99 %. Workshop: ream d0 (or flow-test and sort).
tolerances:                    # deviations from each drawing value, every hole and shim independently
  samples: 32                  # copies per trial if the yield is an objective or min_yield is set
  # The yield is an objective, not the `min_yield: 0.95` constraint: until some trial meets a
  # constraint, a constrained NSGA-II ranks trials by their constraint excess alone and ignores the
  # objectives, and here it stalled on designs with 30 of 32 passing copies (measured: 2,000 and 3,000
  # trials, population 50 and 100, no feasible trial). Maximised, the yield takes the search to
  # designs with every copy passing; the report judges each proposal against signoff_yield (95 %)
  # with proposal_samples copies at the proposals' resolution.
  proposal_samples: 512        # copies for the baseline and each proposal (scrambled Sobol'), at the proposals'
                               # resolution: 512 of 512 passing is a Wilson interval of 99.3-100 %; the
                               # simplification checks every revert with the same copies
  max_proposal_samples: 4096   # the sign-off doubles the copies while the interval straddles the 95 %, up to
                               # this (then "undecided at the cap": not signed)
  parameters:
    inlet_diameter: {distribution: uniform, tolerance: 0.03, unit: mm, provenance: "assumed: drilled, not reamed: about IT11 (60 um) for 1-3 mm"}
    d0:             {distribution: normal, tolerance: 0.02, sigmas: 3, unit: mm, provenance: "assumed: drilled and reamed, +-0.02 mm at 3 sigma (as in j6h36_sobol)"}
    inlet_position: {distribution: normal, tolerance: 0.05, sigmas: 3, unit: mm, provenance: "assumed: CNC hole position along the inner tube, +-0.05 mm at 3 sigma"}
    shim_thickness: {distribution: truncnormal, tolerance: 0.01, sigmas: 2, unit: mm, provenance: "assumed: precision spring-steel strip, about +-0.01 mm (EN 10140 class for 0.1-0.5 mm)"}
