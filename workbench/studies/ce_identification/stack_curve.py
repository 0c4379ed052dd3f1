"""The compression stack as built in a ``ce_identification`` study: its lift against pressure.

The stack is the study's ``shim_stack`` (the design-file form of
:func:`workbench.shim.stack.shim_stack_from_mapping`: shims face to clamp with diameters and
thicknesses, clamp radius, optional preload and lift stop) or, without one, the design's stack of
equal shims (eq. 17). The mechanics are :mod:`workbench.shim.contact` (annular Kirchhoff shims in
frictionless contact); this module only calls them and collects the numbers.
"""

from __future__ import annotations

import dataclasses

import numpy as np
import pandas as pd

from workbench.damper.model import VALVE_LIFT_TABLE
from workbench.damper.valve import LIFT_KNOTS
from workbench.shim.contact import cracking_pressure, lift_table, stack_response, stop_pressure
from workbench.shim.stack import ShimStack, equal_radius_stack, shim_stack_from_mapping

#: Label of the damper case that uses the as-built stack's lift table.
STACK_CASE = "as-built stack (lift table)"


def study_stack(mapping, geom) -> ShimStack:
    """The study's as-built stack, or the design's equal-radius one (``mapping`` None)."""
    r0, r1, r2, rs, h, E, nu = geom
    if mapping is None:
        return equal_radius_stack(h, r0, rs, youngs_modulus=E, poisson_ratio=nu)
    return shim_stack_from_mapping(mapping, youngs_modulus=E, poisson_ratio=nu)


def stack_curve(stack: ShimStack, pressures_MPa) -> tuple[pd.DataFrame, dict]:
    """Lift, effective Cw, tangent stiffness, seat and stop forces, stress per shim at each pressure.

    Returns the table (display units in the column names) and a summary: cracking and stop
    pressures [Pa], the lift table (knots [Pa], lifts [m]), whether the stack is eq. (17)'s.
    """
    P = np.asarray(pressures_MPa, dtype=float) * 1e6
    r = stack_response(stack, P)
    df = pd.DataFrame({"pressure_MPa": P / 1e6, "lift_um": r.lift * 1e6, "effective_Cw_m4": r.effective_cw,
                       "stiffness_MPa_per_mm": r.stiffness / 1e9, "seat_force_N": r.seat_force,
                       "stop_force_N": r.stop_force})
    for i in range(stack.n_shims):
        df[f"shim{i + 1}_stress_MPa"] = r.max_bending_stress[:, i] / 1e6
    table = lift_table(stack, n_knots=LIFT_KNOTS, p_max=float(max(P.max(), 1e6)) * 4.0)
    summary = {"cracking_pressure": cracking_pressure(stack), "stop_pressure": stop_pressure(stack),
               "table": table, "equal_radius": stack.is_equal_radius, "n_shims": stack.n_shims}
    return df, summary


def with_lift_table(batch, table, rows):
    """The batch with the stack's lift table on ``rows`` (the others keep eq. 17: NaN rows)."""
    tab = np.full((len(batch), LIFT_KNOTS, 2), np.nan)
    tab[rows] = table.padded(LIFT_KNOTS)
    return dataclasses.replace(batch, params={**batch.params, VALVE_LIFT_TABLE: tab})


def stack_figure(df: pd.DataFrame, summary: dict, out) -> None:
    """Lift and tangent stiffness against the valve pressure (the knee where a gap closes)."""
    from workbench.reports.plotting import pyplot

    plt = pyplot()
    fig, (ax_w, ax_k) = plt.subplots(2, 1, figsize=(8, 6), sharex=True)
    ax_w.plot(df["pressure_MPa"], df["lift_um"], "o-", label="contact solution")
    t = summary["table"]
    p = np.linspace(0.0, df["pressure_MPa"].max(), 200)
    ax_w.plot(p, t(p * 1e6) * 1e6, "--", label=f"lift table of the damper kernels ({t.pressure.size} knots)")
    ax_w.set(ylabel="lift w(r_s) [um]", title="the compression stack as built: lift against valve pressure")
    ax_w.legend(fontsize=8)
    ax_w.grid(alpha=0.3)
    ax_k.plot(df["pressure_MPa"], df["stiffness_MPa_per_mm"], "o-")
    ax_k.set(xlabel="valve pressure on the face shim (Ce P) [MPa]", ylabel="tangent stiffness dP/dw [MPa/mm]")
    ax_k.grid(alpha=0.3)
    out.figure("stack_curve", fig)
