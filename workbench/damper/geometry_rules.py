"""Can the drawing be built? Every rule that relates the parts of a design to each other.

Each rule gives a :class:`~workbench.errors.FileProblem` whose message names the direction that
fixes it ("make the rod smaller than 36 mm, or the bore larger than 43.3 mm"). Errors are drawings
whose physics would be meaningless (a rod as wide as the bore, holes that overlap or are never
passed by the piston); warnings are drawings that are only unusual.
"""

from __future__ import annotations

import numpy as np

from workbench.errors import FileProblem

MAX_SHIM_THICKNESS = 1.0e-3  # [m] valve shims are spring-steel discs of 0.1-0.5 mm; a 1 mm "shim" is a plate
MIN_SHIM_THICKNESS = 5.0e-5  # [m] thinner shims than 0.05 mm are not made (usual, a warning)
MAX_ROD_RATIO = 0.9  # d/D above it leaves a piston ring narrower than 5 % of the bore: no seal, no annulus
USUAL_ROD_RATIO = (0.2, 0.75)  # d/D of hydraulic dampers and cylinders


def _mm(v: float) -> str:
    return f"{v * 1e3:.4g} mm"


def _err(key, value, message) -> FileProblem:
    return FileProblem("", key, value, message, None, "error")


def _warn(key, value, message) -> FileProblem:
    return FileProblem("", key, value, message, None, "warning")


def _body(p) -> list[FileProblem]:
    out = []
    D, d, s_a = p["D"], p["d"], p["s_a"]
    if d >= D:
        out.append(_err("parameters.d", d, f"the rod ({_mm(d)}) must be narrower than the bore D = {_mm(D)}: "
                        f"make d smaller than {_mm(MAX_ROD_RATIO * D)} or D larger than {_mm(d / MAX_ROD_RATIO)}"))
    elif d / D > MAX_ROD_RATIO:
        out.append(_err("parameters.d", d, f"a {_mm(d)} rod in a {_mm(D)} bore (d/D = {d / D:.3f} > "
                        f"{MAX_ROD_RATIO}) leaves no room for a piston seal: make d smaller than "
                        f"{_mm(MAX_ROD_RATIO * D)} or D larger than {_mm(d / MAX_ROD_RATIO)}"))
    elif not USUAL_ROD_RATIO[0] <= d / D <= USUAL_ROD_RATIO[1]:
        out.append(_warn("parameters.d", d, f"d/D = {d / D:.3f} is unusual (dampers have "
                         f"{USUAL_ROD_RATIO[0]}-{USUAL_ROD_RATIO[1]}); check the rod and bore diameters"))
    travel = p["H"] - p["H_p"]
    if travel < s_a:
        out.append(_err("parameters.H", p["H"], f"the piston travel H - H_p = {_mm(travel)} is shorter than the "
                        f"stroke s_a = {_mm(s_a)}: make H at least s_a + H_p = {_mm(s_a + p['H_p'])}, "
                        "or the stroke shorter"))
    if p["R2"] <= p["R1"]:
        out.append(_err("parameters.R2", p["R2"], f"the port restriction's outer radius must exceed R1 = "
                        f"{_mm(p['R1'])}: make R2 larger (or R1 smaller)"))
    if p["d0"] >= d:
        out.append(_warn("parameters.d0", p["d0"], f"the constant orifice ({_mm(p['d0'])}) is as wide as the rod "
                         f"({_mm(d)}); check its unit"))
    if p["vapour_pressure"] >= p["P0"]:
        out.append(_err("parameters.vapour_pressure", p["vapour_pressure"],
                        f"the cavitation floor must lie below the reservoir pressure P0 = {p['P0']:g} Pa: lower it"))
    return out


def _valve(p, h, symbols) -> list[FileProblem]:
    out = []
    r = [p[k] for k in ("r0", "r1", "r2", "r_s")]
    names = ("r0", "r1", "r2", "r_s")
    for (a, ra), (b, rb) in zip(zip(names, r), zip(names[1:], r[1:])):
        bad = rb < ra if b == "r_s" else rb <= ra
        if bad:
            out.append(_err(f"parameters.{b}", rb, f"the valve radii must run r0 < r1 < r2 <= r_s, but {b} = "
                            f"{_mm(rb)} is not beyond {a} = {_mm(ra)}: make {b} larger or {a} smaller"))
    if p["r_s"] >= p["D"] / 2:
        out.append(_err("parameters.r_s", p["r_s"], f"the shims ({_mm(p['r_s'])} radius) must fit inside the "
                        f"bore (radius {_mm(p['D'] / 2)}): make r_s smaller"))
    for k, t in enumerate(h):
        key = f"shim_stack.thicknesses[{k}]"
        name = symbols[k] if k < len(symbols) else f"h{k + 1}"
        if t >= MAX_SHIM_THICKNESS:
            out.append(_err(key, t, f"shim {name} ({_mm(t)}) must be thinner than {_mm(MAX_SHIM_THICKNESS)} "
                            "(a thicker disc is a plate, not a valve shim): make it thinner, or check its unit"))
        elif t < MIN_SHIM_THICKNESS:
            out.append(_warn(key, t, f"shim {name} ({_mm(t)}) is thinner than any made "
                             f"({_mm(MIN_SHIM_THICKNESS)}); check its unit"))
    if not h.size:
        out.append(_err("shim_stack.thicknesses", [], "the stack needs at least one shim"))
    return out


def _holes(p, x, dia, outlets) -> list[FileProblem]:
    out = []
    half, d = p["s_a"] / 2, p["d"]
    for k, (xk, dk) in enumerate(zip(x, dia)):
        key = f"inlet_orifices.holes[{k}]"
        if dk <= 0:
            out.append(_err(key, dk, f"hole {k + 1}'s diameter must be > 0"))
        elif dk >= d:
            out.append(_err(key, dk, f"hole {k + 1} ({_mm(dk)}) must be narrower than the rod it is drilled in "
                            f"(d = {_mm(d)}): drill it smaller"))
        if abs(xk) > half:
            out.append(_err(key, xk, f"hole {k + 1} at {_mm(xk)} lies beyond the stroke (-{_mm(half)} .. "
                            f"{_mm(half)}): the piston never reaches it; move it {'down' if xk > 0 else 'up'} to "
                            f"within {_mm(half)} of mid-stroke"))
        elif abs(xk) + dk / 2 > half:
            out.append(_warn(key, xk, f"hole {k + 1} at {_mm(xk)} reaches past the stroke end ({_mm(half)}): "
                             "part of it is never covered"))
    order = np.argsort(x)
    for a, b in zip(order[:-1], order[1:]):
        gap = x[b] - x[a]
        need = (dia[a] + dia[b]) / 2
        if gap < need:
            out.append(_err(f"inlet_orifices.holes[{b}]", x[b], f"holes {a + 1} and {b + 1} overlap: centres "
                            f"{_mm(gap)} apart, but their radii add to {_mm(need)}; move them at least "
                            f"{_mm(need)} apart, or drill them so that their diameters add to less than "
                            f"{_mm(2 * gap)}"))
    for k, dk in enumerate(outlets):
        if dk >= d:
            out.append(_err(f"outlet_orifices[{k}]", dk, f"outlet hole {k + 1} ({_mm(dk)}) must be narrower "
                            f"than the rod (d = {_mm(d)}): drill it smaller"))
    if x.size and not outlets.size:
        out.append(_err("outlet_orifices", [], "a design with inlet holes needs at least one outlet hole"))
    return out


def geometry_problems(design) -> list[FileProblem]:
    """Every rule the first design of a batch breaks (:class:`~workbench.errors.FileProblem`, key paths
    of a design file)."""
    p = {k: float(v[0]) for k, v in design.params.items() if np.ndim(v) == 1}
    x = design.inlet_positions[0]
    open_ = np.isfinite(x)
    dia = design.inlet_diameters[0][open_]
    outlets = design.outlet_diameters[0][np.isfinite(design.outlet_diameters[0])]
    h = design.shim_thicknesses[0][np.isfinite(design.shim_thicknesses[0])]
    return _body(p) + _valve(p, h, design.shim_symbols) + _holes(p, x[open_], dia, outlets)
