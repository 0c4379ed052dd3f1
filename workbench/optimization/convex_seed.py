"""A convex start for the search: the inlet-hole layout the target envelope asks for.

Quasi-static reading of the extension stroke (design note, eqs. 1, 3, 12-13): at a target force
``F*(x)`` (the centre line of the envelope) and the excitation's velocity ``v(x)``,

1. chamber pressure ``P*(x) = (F*(x) - f_c) / A_ann``                                  (eq. 1)
2. flow the orifices must pass ``Q*(x) = A_ann v(x) - Q_leak(P*)``                   (eqs. 3, 10)
3. effective area ``A*(x) = Q* / (Cd1 sqrt(2 P* / rho(P*)))``                         (eq. 12)
4. rod-path area ``A_s*(x) = A*(x) - pi/4 d0^2`` (physical reading: d0 sees the full drop)
5. inlet open area, the series formula inverted:
   ``A_in*(x) = A_s* A_out / sqrt(A_out^2 - A_s*^2)``                                 (eq. 13)

Then a sparse set of holes is fitted to the schedule ``A_in*(x)`` as a convex problem: hole
areas ``a_k >= 0`` on a grid of candidate positions ``x_k``, open area at ``x`` =
``sum_k a_k [x < x_k]`` (the paper's step law), weighted least squares (relative to the
schedule) plus an L1 term for few holes, solved with Clarabel (``cp.CLARABEL``). ``d0`` is
chosen by solving this problem for each standard drill size and keeping the best fit. The
solution is then made manufacturable: neighbouring candidates merged into one hole, areas rounded
to standard drill sizes, the hole count capped, and the holes moved apart until the ligament
between the edges of neighbouring holes of a row holds.

The quasi-static reading ignores the oil's compressibility, which delays the force rise in the
dynamic model (the paper's "dynamic hysteresis"); the seed is a start, and the search reports how
good it was (its own violation) against what the search found.
"""

from __future__ import annotations

import dataclasses
import math
from collections.abc import Mapping

import numpy as np

from workbench.damper import model
from workbench.damper.design import DamperDesigns
from workbench.damper.metrics import Envelope
from workbench.errors import InputError
from workbench.excitation import Excitation
from workbench.optimization.space import DesignSpace


@dataclasses.dataclass
class InletSchedule:
    """The open-area schedule of the extension stroke at displacements ``x`` [m]: the inlet area
    [m^2] the centre line of the envelope needs (``inlet_area``), and the band the envelope allows
    (``inlet_area_min`` from its upper force bound, ``inlet_area_max`` from its lower one), with
    the intermediate quantities of the centre line (SI units)."""

    x: np.ndarray
    velocity: np.ndarray
    target_force: np.ndarray
    pressure: np.ndarray
    effective_area: np.ndarray
    inlet_area: np.ndarray
    inlet_area_min: np.ndarray
    inlet_area_max: np.ndarray
    d0: float
    below_d0: np.ndarray  # samples where even d0 alone passes more than the lower bound allows


def required_effective_area(design: DamperDesigns, x: np.ndarray, v: np.ndarray, force: np.ndarray,
                            storage: bool = True) -> tuple[np.ndarray, np.ndarray]:
    """Steps 1-3 of the module docstring for design 0 along a force trajectory ``force(x)``
    [N] at velocities ``v(x)`` [m/s] > 0: returns (P* [Pa], A* [m^2]).

    ``storage=True`` also keeps the compressibility term of eq. (8) along the trajectory,
    ``Q* = A_ann v - Q_leak - V(x) kappa(P*) dP*/dx v``: the oil stored while the pressure rises
    (and released while it falls) is flow the orifices need not (or must) pass, which is what
    makes the dynamic loop lag the quasi-static one.
    """
    from workbench.damper import geometry, oil

    d = design[0:1]
    p = {k: float(val[0]) for k, val in d.params.items() if np.ndim(val) == 1}
    a_ann = float(geometry.annulus_area(p["D"], p["d"]))
    F = np.asarray(force, float)
    P = np.maximum(F - p["f_c"], 0.02 * np.maximum(F, 1.0)) / a_ann           # eq. (1)
    rho, mu = model.oil_state(d, P[None, :])
    rho, mu = rho[0], mu[0]
    leak = model.design_constants(d)[0, model.IDX["leak_ext"]] * P / mu        # eq. (10)
    Q = a_ann * v - leak                                                       # eq. (3)
    if storage:
        V, _ = geometry.chamber_volumes(x, p["D"], p["d"], p["H"], p["H_p"])   # eq. (9), design note
        kappa = oil.storage_coefficient(P + p["P0"], p["eps0"], p["P0"], p["beta_e0"])
        Q = Q - V * kappa * np.gradient(P, x) * v                              # eq. (8)
    A = np.maximum(Q, 0.0) / (p["Cd1"] * np.sqrt(2.0 * P / rho))              # eq. (12)
    return P, A


def _extension_samples(envelope: Envelope, excitation: Excitation, max_samples: int):
    if envelope.branch != "extension":
        raise InputError("the convex seed fits the extension stroke: give an extension envelope")
    last = excitation.last_cycle()
    eps = 1e-9 * excitation.velocity_amplitude
    m = last & (excitation.v > eps) & (excitation.x >= envelope.x[0]) & (excitation.x <= envelope.x[-1])
    idx = np.flatnonzero(m)
    if idx.size < 3:
        raise InputError("the excitation has fewer than 3 extension samples inside the envelope")
    if idx.size > max_samples:
        idx = idx[np.unique(np.linspace(0, idx.size - 1, max_samples).round().astype(int))]
    return excitation.x[idx], excitation.v[idx]


def _inlet_from_effective(A, a0, a_out):
    """Step 4-5: inlet area from the effective area (physical reading), NaN where the rod path
    would need at least the outlets' area (any inlet area will do: unbounded above)."""
    a_s = np.maximum(A - a0, 0.0)
    with np.errstate(invalid="ignore", divide="ignore"):
        a_in = a_s * a_out / np.sqrt(a_out**2 - a_s**2)                         # eq. (13) inverted
    return np.where(a_s < a_out, a_in, np.inf)


def inlet_schedule(design: DamperDesigns, envelope: Envelope, excitation: Excitation, d0: float, *,
                   outlet_area: float | None = None, storage: bool = True, max_samples: int = 120,
                   max_inlet_area: float | None = None) -> InletSchedule:
    """The inlet open area the envelope asks for with the constant orifice ``d0`` [m]."""
    x, v = _extension_samples(envelope, excitation, max_samples)
    lo = np.interp(x, envelope.x, envelope.lower)
    up = np.interp(x, envelope.x, envelope.upper)
    centre = 0.5 * (lo + up)
    a_out = float(design.outlet_area[0]) if outlet_area is None else float(outlet_area)
    a0 = np.pi / 4 * d0**2
    P, A = required_effective_area(design, x, v, centre, storage)
    _, A_up = required_effective_area(design, x, v, up, storage)     # most force: least area
    f_c = float(design.params["f_c"][0])
    _, A_lo = required_effective_area(design, x, v, np.maximum(lo, f_c + 1.0), storage)
    a_in = _inlet_from_effective(A, a0, a_out)
    a_min = _inlet_from_effective(A_up, a0, a_out)
    a_max = np.where(lo > f_c + 1.0, _inlet_from_effective(A_lo, a0, a_out), np.inf)
    cap = np.inf if max_inlet_area is None else float(max_inlet_area)
    a_in = np.minimum(a_in, cap)
    a_min = np.minimum(a_min, cap)
    return InletSchedule(x, v, centre, P, A, a_in, a_min, np.minimum(a_max, np.inf), float(d0), A_lo < a0)


@dataclasses.dataclass
class HoleFit:
    """Result of the convex fit: candidate positions, fitted areas, objective terms, status."""

    candidates: np.ndarray
    areas: np.ndarray
    residual: float
    band_violation: float
    l1: float
    status: str
    solver: str


def fit_inlet_areas(schedule: InletSchedule, candidates: np.ndarray, *, l1_weight: float = 1e-3,
                    centre_weight: float = 0.1, area_scale: float = 1e-6, max_hole_area: float | None = None,
                    solver: str = "CLARABEL") -> HoleFit:
    """Non-negative hole areas on candidate positions fitting an open-area schedule (convex).

    With ``s = area_scale`` [m^2], ``u = a / s``, the step law ``(M u)_j = sum_k u_k [x_j < x_k]``
    (eq. 12) and relative weights ``w_j = s / (A_j + pi/4 d0^2)`` (relative error of the effective
    area, about half the relative force error)::

        min  mean_j w_j^2 [ (A_min,j/s - (M u)_j)_+^2 + ((M u)_j - A_max,j/s)_+^2 ]      (band)
           + centre_weight mean_j w_j^2 ((M u)_j - A_j/s)^2                            (centre line)
           + l1_weight sum_k u_k                                                        (few holes)
        s.t. 0 <= u_k (<= max_hole_area / s)

    a convex quadratic programme (solved with Clarabel by default).
    """
    x = schedule.x
    c = np.asarray(candidates, float)
    if c.size == 0:
        raise InputError("no candidate hole positions")
    M = (x[:, None] < c[None, :]).astype(float)  # step law, eq. (12)
    s = float(area_scale)
    big = 1e6
    a_min = np.minimum(schedule.inlet_area_min / s, big)
    a_max = np.where(np.isfinite(schedule.inlet_area_max), np.minimum(schedule.inlet_area_max / s, big), big)
    centre = schedule.inlet_area / s
    centre = np.where(np.isfinite(centre), np.minimum(centre, big), np.minimum(a_max, big))
    w = 1.0 / (centre + np.pi / 4 * schedule.d0**2 / s)  # relative error of the effective area ~ force error / 2
    prob, par, u = _fit_problem(x, c, None if max_hole_area is None else max_hole_area / s)
    par["w"].value = w
    par["wc"].value = np.sqrt(centre_weight) * w
    par["wa_min"].value = w * a_min
    par["wa_max"].value = w * a_max
    par["wcc"].value = np.sqrt(centre_weight) * w * centre
    par["l1_weight"].value = float(l1_weight)
    import cvxpy as cp

    from workbench.identification.convex import solver_options  # imports cvxpy: here, when needed

    name = solver.upper()
    prob.solve(solver=getattr(cp, name), **solver_options(name))
    if u.value is None:
        raise InputError(f"the convex hole fit did not solve (status {prob.status!r})")
    uu = np.maximum(np.asarray(u.value, float), 0.0)
    mu_ = M @ uu
    bv = float(np.mean((w * np.maximum(a_min - mu_, 0)) ** 2 + (w * np.maximum(mu_ - a_max, 0)) ** 2))
    res = float(np.mean((w * (mu_ - centre)) ** 2))
    return HoleFit(c, uu * s, res, bv, float(np.sum(uu)), str(prob.status), name)


_PROBLEMS: dict = {}


def _fit_problem(x: np.ndarray, candidates: np.ndarray, u_max):
    """The QP of :func:`fit_inlet_areas` with its data as cvxpy Parameters (DPP), built once per
    set of rows and candidates: later solves (the d0 scan) skip the canonicalisation.

    The open areas ``y = M u`` are variables tied to ``u`` by the step law written as a recursion
    over the rows in order of ``x``: ``y_i - y_(i+1) = sum of u_k with x_i < x_k <= x_(i+1)`` and
    ``y_last = sum of u_k beyond the last row``. The same problem as with the dense ``M`` (every
    candidate enters one equation), but its KKT system is sparse: measured 25x faster solves."""
    import cvxpy as cp
    import scipy.sparse as sp

    key = (x.tobytes(), candidates.tobytes(), u_max)
    if key in _PROBLEMS:
        return _PROBLEMS[key]
    J, K = len(x), len(candidates)
    order = np.argsort(x, kind="stable")
    xs = x[order]
    # row of the recursion each candidate enters: the last sorted row below it (-1: below every row)
    seg = np.searchsorted(xs, candidates, side="left") - 1
    enters = seg >= 0
    C = sp.csr_matrix((np.ones(int(enters.sum())), (seg[enters], np.flatnonzero(enters))), shape=(J, K))
    B = sp.eye(J, format="csr") - sp.eye(J, k=1, format="csr")  # y_i - y_(i+1); the last row y_last
    par = {"w": cp.Parameter(J), "wc": cp.Parameter(J), "wa_min": cp.Parameter(J), "wa_max": cp.Parameter(J),
           "wcc": cp.Parameter(J), "l1_weight": cp.Parameter(nonneg=True)}
    u = cp.Variable(K, nonneg=True)
    ys = cp.Variable(J)  # open areas at the sorted rows
    y = ys[np.argsort(order, kind="stable")]  # back in the rows' order
    wMu = cp.multiply(par["w"], y)
    band = cp.sum_squares(cp.pos(par["wa_min"] - wMu)) + cp.sum_squares(cp.pos(wMu - par["wa_max"]))
    fit = cp.sum_squares(cp.multiply(par["wc"], y) - par["wcc"])  # centre weight folded into the data (DPP)
    obj = band / J + fit / J + par["l1_weight"] * cp.sum(u)
    cons = [B @ ys == C @ u] + ([] if u_max is None else [u <= u_max])
    prob = cp.Problem(cp.Minimize(obj), cons)
    _PROBLEMS[key] = (prob, par, u)
    return _PROBLEMS[key]


def quantise_holes(positions: np.ndarray, areas: np.ndarray, count: int):
    """``count`` holes carrying a fitted area distribution: the total area is cut into ``count``
    equal slices in order of position; each hole gets its slice's area at the slice's
    area-weighted mean position. Returns (positions, areas)."""
    keep = areas > 0
    p, a = positions[keep], areas[keep]
    if count < 1 or a.sum() <= 0:
        return np.zeros(0), np.zeros(0)
    cum = np.concatenate([[0.0], np.cumsum(a)])
    levels = np.linspace(0.0, cum[-1], count + 1)
    out_p, out_a = [], []
    for lo, hi in zip(levels[:-1], levels[1:]):
        share = np.clip(np.minimum(cum[1:], hi) - np.maximum(cum[:-1], lo), 0.0, None)
        out_a.append(share.sum())
        out_p.append(float(np.sum(share * p) / share.sum()))
    return np.array(out_p), np.array(out_a)


def schedule_score(schedule: InletSchedule, positions, diameters, *, area_scale: float,
                   centre_weight: float = 0.1) -> float:
    """The band and centre-line terms of :func:`fit_inlet_areas` for a discrete set of holes."""
    x = schedule.x
    a = np.pi / 4 * np.asarray(diameters, float) ** 2
    open_area = ((x[:, None] < np.asarray(positions, float)[None, :]) * a[None, :]).sum(axis=1) / area_scale
    big = 1e6
    a_min = np.minimum(schedule.inlet_area_min / area_scale, big)
    a_max = np.where(np.isfinite(schedule.inlet_area_max), np.minimum(schedule.inlet_area_max / area_scale, big), big)
    centre = schedule.inlet_area / area_scale
    centre = np.where(np.isfinite(centre), np.minimum(centre, big), a_max)
    # relative error of the effective area ~ force error / 2
    w = 1.0 / (centre + np.pi / 4 * schedule.d0**2 / area_scale)
    band = np.mean((w * np.maximum(a_min - open_area, 0)) ** 2 + (w * np.maximum(open_area - a_max, 0)) ** 2)
    return float(band + centre_weight * np.mean((w * (open_area - centre)) ** 2))


def manufacturable_holes(positions, areas, *, drills: np.ndarray, max_count: int, ligament: float,
                         rows: int, min_gap: float, max_position: float):
    """Round hole areas to drill sizes, split holes larger than the largest drill, cap the count,
    and push holes apart until ``wall >= ligament`` within each row and every centre spacing is at
    least ``min_gap``. Returns (positions, diameters) [m], sorted."""
    drills = np.sort(np.asarray(drills, float))
    a_max = np.pi / 4 * drills[-1] ** 2
    pos, area = [], []
    for xi, ai in zip(positions, areas):
        k = max(1, math.ceil(ai / a_max - 1e-9))
        pos += [xi] * k
        area += [ai / k] * k
    pos, area = np.array(pos, float), np.array(area, float)
    while len(pos) > max_count:  # merge the closest pair
        j = int(np.argmin(np.diff(pos)))
        a = area[j] + area[j + 1]
        x = (pos[j] * area[j] + pos[j + 1] * area[j + 1]) / a
        pos = np.concatenate([pos[:j], [x], pos[j + 2:]])
        area = np.concatenate([area[:j], [min(a, a_max)], area[j + 2:]])
    dia = np.array([drills[np.argmin(np.abs(np.pi / 4 * drills**2 - ai))] for ai in area])
    order = np.argsort(pos, kind="stable")
    pos, dia = pos[order], dia[order]
    for k in range(1, len(pos)):
        need = pos[k - 1] + min_gap
        if k >= rows:
            need = max(need, pos[k - rows] + 0.5 * (dia[k] + dia[k - rows]) + ligament)
        pos[k] = max(pos[k], need)
    keep = pos <= max_position
    return pos[keep], dia[keep]


@dataclasses.dataclass
class ConvexSeed:
    """The convex seed: its point, the schedule it was fitted to and the fit."""

    point: dict
    schedule: InletSchedule
    fit: HoleFit
    positions: np.ndarray
    diameters: np.ndarray
    d0_scan: list[tuple[float, float]]


def convex_seed(space: DesignSpace, envelope: Envelope, excitation: Excitation, *, ligament: float = 0.5e-3,
                rows: int = 2, l1_weight: float = 1e-3, centre_weight: float = 0.1, storage: bool = True,
                candidate_step: float | None = None, solver: str = "CLARABEL") -> ConvexSeed:
    """The convex start of the module docstring as a point of ``space`` (needs a free layout:
    ``inlet_first`` and ``inlet_gap``; for other layouts the positions stay and only the hole
    sizes and d0 are fitted)."""
    base = space.base
    vars_ = space.variables
    dia_values = vars_["inlet_diameter"].values if "inlet_diameter" in vars_ else None
    drills = dia_values.grid() if dia_values is not None else np.array([float(np.nanmean(base.inlet_diameters))])
    if drills is None:  # continuous range: 0.05 mm drills inside it
        drills = np.arange(math.ceil(dia_values.lowest / 5e-5), math.floor(dia_values.highest / 5e-5) + 1) * 5e-5
    d0_values = vars_["d0"].values if "d0" in vars_ else None
    d0_grid = d0_values.grid() if d0_values is not None else None
    if d0_values is not None and d0_grid is None:
        d0_grid = np.linspace(d0_values.lowest, d0_values.highest, 13)
    if d0_grid is None:
        d0_grid = np.array([float(base.params["d0"][0])])
    max_count = space.max_inlets
    s_half = float(base.params["s_a"][0]) / 2
    a_hole_max = np.pi / 4 * drills.max() ** 2
    free = space.layout == "free"
    if free:
        first = vars_["inlet_first"].values
        gap = vars_["inlet_gap"].values
        step = candidate_step or max(first.step or 1e-4, 2e-4)
        hi = min(s_half - drills.max() / 2, first.highest + (max_count - 1) * gap.highest)
        candidates = np.arange(first.lowest, hi + 1e-12, step)
        min_gap = gap.lowest
    else:
        bp = base.inlet_positions[0]
        candidates = np.sort(bp[np.isfinite(bp)])
        min_gap = 0.0
    area_scale = np.pi / 4 * drills.min() ** 2
    count_var = vars_.get("inlet_count")
    lo_count = int(count_var.values.lowest) if count_var else max_count
    scan = []
    best = None
    for d0 in d0_grid:
        sched = inlet_schedule(base, envelope, excitation, float(d0), storage=storage,
                               max_inlet_area=max_count * a_hole_max)
        fit = fit_inlet_areas(sched, candidates, l1_weight=l1_weight, centre_weight=centre_weight,
                              area_scale=area_scale, max_hole_area=None if free else a_hole_max, solver=solver)
        # what the holes cannot fix: where d0 alone passes more than the lower force bound allows
        excess = float(np.mean(sched.below_d0))
        if free:
            options = []
            for count in range(lo_count, max_count + 1):
                qp, qa = quantise_holes(fit.candidates, fit.areas, count)
                if len(qp) == 0:
                    qp, qa = np.array([first.lowest]), np.array([area_scale])
                pos, dia = manufacturable_holes(qp, qa, drills=drills, max_count=max_count, ligament=ligament,
                                                rows=rows, min_gap=min_gap, max_position=s_half - drills.max() / 2)
                while len(pos) < lo_count:  # pad with small holes covered last
                    pos = np.append(pos, pos[-1] + max(min_gap, dia[-1] + ligament))
                    dia = np.append(dia, drills.min())
                options.append((schedule_score(sched, pos, dia, area_scale=area_scale, centre_weight=centre_weight),
                                count, pos, dia))
            score, _, pos, dia = min(options, key=lambda o: o[0])
        else:
            pos = fit.candidates
            dia = np.array([drills[np.argmin(np.abs(np.pi / 4 * drills**2 - a))] for a in fit.areas])
            score = schedule_score(sched, pos, dia, area_scale=area_scale, centre_weight=centre_weight)
        score += excess
        scan.append((float(d0), score))
        if best is None or score < best[0]:
            best = (score, float(d0), sched, fit, pos, dia)
    _, d0, sched, fit, pos, dia = best
    point = _point_from_holes(space, pos, dia, d0)
    rp, rd = space.holes(point)
    return ConvexSeed(point, sched, fit, rp, rd, scan)


def _point_from_holes(space: DesignSpace, pos, dia, d0) -> dict:
    """A point of ``space`` with these holes and d0; other variables at the base design's values
    (rounded onto their allowed values)."""
    base = space.base
    params = space.parameters()
    point: dict[str, float] = {}
    n = len(pos)
    for name, var in space.variables.items():
        v = var.values
        if name == "inlet_count":
            point[name] = v.round(n)
        elif name == "inlet_first":
            point[name] = v.round(pos[0])
        elif name == "inlet_gap":
            gaps = np.diff(pos)
            if var.each:
                for k in range(1, space.max_inlets):
                    point[f"inlet_gap_{k}"] = v.round(gaps[k - 1] if k - 1 < len(gaps) else v.lowest)
            else:
                point[name] = v.round(np.median(gaps) if len(gaps) else v.lowest)
        elif name == "inlet_diameter":
            if var.each:
                for k in range(space.max_inlets):
                    point[f"inlet_diameter_{k}"] = v.round(dia[k] if k < len(dia) else dia[-1])
            else:
                point[name] = v.round(np.sqrt(np.mean(dia**2)))
        elif name == "d0":
            point[name] = v.round(d0)
        elif name == "shim_count":
            point[name] = v.round(base.n_shims[0])
        elif name == "shim_thickness":
            t = base.shim_thicknesses[0]
            t = t[np.isfinite(t)]
            if var.each:
                for k in range(space.max_shims):
                    point[f"shim_thickness_{k}"] = v.round(t[k] if k < len(t) else t[-1])
            else:
                point[name] = v.round(float(np.mean(t)))
        else:
            point[name] = v.round(float(base.value(name)[0]))
    # keep the gaps' cumulative rounding from drifting: re-snap each position in turn
    if "inlet_gap" in space.variables and space.variables["inlet_gap"].each and "inlet_first" in point:
        x = point["inlet_first"]
        for k in range(1, min(n, space.max_inlets)):
            vals = params[f"inlet_gap_{k}"]
            want = pos[k] - x
            g = vals.round(want + 0.5 * vals.step - 1e-12) if vals.step else vals.round(want)  # round up
            point[f"inlet_gap_{k}"] = g
            x += g
    missing = set(params) - set(point)
    if missing:
        raise InputError(f"convex seed: no value for {sorted(missing)}")
    return point


def seed_summary(seed: ConvexSeed) -> Mapping[str, object]:
    """A few figures of the seed for the report (display units)."""
    return {
        "d0_mm": seed.schedule.d0 * 1e3,
        "holes": len(seed.positions),
        "positions_mm": ", ".join(f"{p * 1e3:.1f}" for p in seed.positions),
        "diameters_mm": ", ".join(f"{d * 1e3:.2f}" for d in seed.diameters),
        "fit_residual": seed.fit.residual,
        "band_violation": seed.fit.band_violation,
        "solver": seed.fit.solver,
        "status": seed.fit.status,
        "samples_below_d0": int(seed.schedule.below_d0.sum()),
    }
