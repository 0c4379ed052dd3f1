"""Study kind ``ce_identification``: the shim-stack valve's Cw and Ce (sec. 2.2.5.2, Table 1).

Reports, for the compression shim stack of the design:

- ``Cw`` from Kirchhoff plate theory (uniform reference pressure over r0..r_s and over r1..r2)
  and from the external table's uniform column;
- ``Ce`` of the paper's pressure field from plate theory, for each decay shape and reference
  annulus, beside the table's (the paper's Table 1: 0.3153) and why they differ;
- the lift profile w(r) under the paper's field and under the uniform reference, the largest
  bending stress in each shim, the Mindlin shear correction and whether thin-plate theory holds;
- the effect on the damper: the compression plateau force with each choice of Ce and Cw,
  simulated at the study's excitation (default the nominal bench case, 24.619 mm, 0.64 Hz).

The plate solver is :mod:`workbench.shim`; this package only orchestrates and writes.

Study file::

    kind: ce_identification
    name: j6h36_ce
    design: {base: J6H36-02-00}       # the shim geometry (r0, r1, r2, r_s, h1..h5, E, nu)
    ce_table: data/table1_ce.csv      # pressure_MPa, fea_mm, uniform_mm[, ce]; relative to the study file
    ce_table_label: the paper's Table 1
    flat_at: [peak, zero]             # quadratic decay shapes
    references: [whole_face, plateau] # uniform reference annuli
    pressures_MPa: [0.5, 1.0, 1.5, 2.0, 2.5]
    profile_pressure_MPa: 1.0         # pressure of the w(r) figure
    stack: free                       # or locked
    shear_coefficient: 0.8333         # Mindlin kappa
    excitation: {amplitude_m: 0.024619, frequency_Hz: 0.64, cycles: 2}
    damper_cases:                     # Ce, Cw: a number, "plate" or a table path
      - {label: "paper Ce", Ce: 0.3153, Cw: plate}
      - {label: "plate Ce", Ce: plate, Cw: plate, flat_at: peak, reference: whole_face}
"""

from workbench.studies.ce_identification import report
from workbench.studies.ce_identification.result import Result
from workbench.studies.ce_identification.run import execute
from workbench.studies.ce_identification.schema import Config, check

__all__ = ["Config", "Result", "check", "execute", "run"]


def run(config: Config, ctx):
    """Run the study and write its report (the registry's entry point); returns the Result."""
    result = execute(config, ctx)
    report.write(result, ctx)
    return result
