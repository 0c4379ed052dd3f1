"""Minimal and distinct proposals: a candidate drawing simplified back towards the baseline, and
the candidates grouped into families.

A proposal that changes more of the drawing than it must costs new parts, drawings and approvals
for nothing, and a change that buys nothing can make a criterion worse. :func:`simplify` puts
every *group* of drawing values that differs from the baseline (:func:`changed_groups`: the shim
stack, d0 and each other scalar, each outlet group, the inlet layout as a whole, the inlet
diameters, then hole by hole) back to the baseline's values, one group at a time, and keeps the
revert whenever the drawing still meets its requirements (a ``check`` the caller supplies: the
study's envelopes, constraints and sign-off yield at full resolution). Every round tries each
remaining group of every candidate in one batch and accepts, per candidate, the first passing
group in the order above; it stops when no single revert passes. The result is 1-minimal: putting
any kept group back breaks a requirement, and the requirements it breaks are what that change buys.

Families (:func:`family_distance`): two drawings are of one family when their extension open-area
schedules (d0 plus every inlet hole still open at x, the step coverage of eq. 12, over the
stroke) and their shim-stack bending stiffnesses (sum of h^3, eqs. 14-18) are close.
"""

from __future__ import annotations

import dataclasses
from collections.abc import Callable, Sequence

import numpy as np

from workbench.damper import make_batch
from workbench.damper.design import DamperDesigns

#: two drawings of one family: RMS over the stroke of ln(A_a(x) / A_b(x)) of the extension open
#: area, combined (root-sum-square) with ln(K_a / K_b) of the shim-stack stiffness, below this. An
#: orifice force goes with 1/A^2, so 0.1 is about 20 % in force: more than a drill-grid step of one
#: hole (0.05 mm on a 0.6 mm hole is ~4 % of the total area where it is open), less than a
#: different layout (a hole more or fewer, a cushion hole moved by a millimetre).
FAMILY_DISTANCE = 0.10
_X_POINTS = 2001     # samples of x over the stroke for the open-area schedule
_ATOL = 1e-10        # [m] drawing values equal within this (the grids are 0.01-0.1 mm)


@dataclasses.dataclass(frozen=True)
class Group:
    """A group of drawing values that differs from the baseline: ``key`` names it
    (``"shim stack"``, ``"d0"``, ``"inlet layout"``, ``"inlet hole 3"``), ``text`` says the change
    (``"d0 0.60 → 0.62 mm"``)."""

    key: str
    text: str
    part_of: str = ""  # a part of a larger group ("inlet layout" for a hole): not a change of its own



@dataclasses.dataclass(frozen=True)
class Simplified:
    """A candidate after :func:`simplify`: the simplified ``design`` (batch of one), the groups
    put back to the baseline (``reverted``, in the order they were), the groups kept with the
    requirements that fail when each alone is put back (``kept``: [(group, [requirement, ...])]),
    the rounds the search took, and the requirements the candidate missed as drawn
    (``missed``: they do not count against a revert)."""

    design: DamperDesigns
    reverted: tuple[Group, ...]
    kept: tuple[tuple[Group, tuple[str, ...]], ...]
    rounds: int
    missed: tuple[str, ...] = ()

    @property
    def change_count(self) -> int:
        """Kept changes the workshop sees: the groups that are not parts of another (a new inlet
        layout is one change however many of its holes it needs)."""
        return sum(1 for g, _ in self.kept if not g.part_of)


def _finite(a: np.ndarray) -> np.ndarray:
    return a[np.isfinite(a)]


def _mm(v: float, digits: int = 2) -> str:
    return f"{v * 1e3:.{digits}f}"


def _drawing(d: DamperDesigns, i: int = 0) -> dict:
    """The drawing values of design ``i``: holes sorted by position, shims, outlets, scalars."""
    pos, dia = d.inlet_positions[i], d.inlet_diameters[i]
    ok = np.isfinite(pos)
    order = np.argsort(pos[ok], kind="stable")
    return {"inlet_positions": pos[ok][order], "inlet_diameters": dia[ok][order],
            "shim_thicknesses": _finite(d.shim_thicknesses[i]),
            "outlets": {s: float(d.outlet_diameters[i, idx[0]]) for s, idx in d.outlet_groups.items()},
            "params": {k: float(v[i]) for k, v in d.params.items() if np.ndim(v) == 1}}


def _same(a, b) -> bool:
    a, b = np.asarray(a, float), np.asarray(b, float)
    return a.shape == b.shape and bool(np.all(np.abs(a - b) <= _ATOL * np.maximum(1.0, np.abs(b))))


def changed_groups(design: DamperDesigns, baseline: DamperDesigns, *, scalars: Sequence[str] = ("d0",)) -> list[Group]:
    """The groups of drawing values in which ``design`` differs from ``baseline``, in the order
    :func:`simplify` tries them: the shim stack, the scalars (``d0`` first), each outlet group,
    the inlet layout as a whole, the inlet diameters as a whole (when the baseline's holes have
    one diameter or the counts agree), then each inlet hole (position and diameter when the
    counts agree, else its diameter back to the baseline's single diameter)."""
    p, b = _drawing(design), _drawing(baseline)
    out = []
    if not _same(p["shim_thicknesses"], b["shim_thicknesses"]):
        out.append(Group("shim stack", f"shims {_stack(b['shim_thicknesses'])} → {_stack(p['shim_thicknesses'])} mm"))
    for name in dict.fromkeys(["d0", *scalars]):
        if name in p["params"] and not _same(p["params"][name], b["params"][name]):
            out.append(Group(name, _scalar_text(baseline, name, b["params"][name], p["params"][name])))
    for sym, v in p["outlets"].items():
        if sym not in scalars and sym in b["outlets"] and not _same(v, b["outlets"][sym]):
            out.append(Group(f"outlet {sym}", f"outlet {sym} Ø{_mm(b['outlets'][sym])} → Ø{_mm(v)} mm"))
    pp, pd_, bp, bd = p["inlet_positions"], p["inlet_diameters"], b["inlet_positions"], b["inlet_diameters"]
    if _same(pp, bp) and _same(pd_, bd):
        return out
    out.append(Group("inlet layout", f"inlet holes {_holes(bp, bd)} → {_holes(pp, pd_)}"))
    uniform = len(bd) > 0 and _same(bd, np.full(len(bd), bd[0]))
    same_count = len(pp) == len(bp)
    base_d = _base_diameters(pd_, bd, same_count) if (uniform or same_count) else None
    if base_d is not None and int(np.sum(np.abs(pd_ - base_d) > _ATOL)) > 1:  # one hole: its own group below
        out.append(Group("inlet diameters", "inlet diameters "
                                            f"{' '.join(_mm(d) for d in _base_diameters(pd_, bd, same_count))} → "
                                            f"{' '.join(_mm(d) for d in pd_)} mm",
                         "inlet layout"))
    for k in range(len(pp)):
        if same_count and not (_same(pp[k], bp[k]) and _same(pd_[k], bd[k])):
            out.append(Group(f"inlet hole {k + 1}", f"inlet hole {k + 1} Ø{_mm(bd[k])}@{_mm(bp[k], 1)} → "
                                                    f"Ø{_mm(pd_[k])}@{_mm(pp[k], 1)} mm", "inlet layout"))
        elif not same_count and uniform and not _same(pd_[k], bd[0]):
            out.append(Group(f"inlet hole {k + 1}", f"inlet hole {k + 1} (at {_mm(pp[k], 1)} mm) "
                                                    f"Ø{_mm(bd[0])} → Ø{_mm(pd_[k])} mm", "inlet layout"))
    return out


def _base_diameters(pd_, bd, same_count):
    return bd.copy() if same_count else np.full(len(pd_), bd[0])


def _stack(t) -> str:
    if len(t) and _same(t, np.full(len(t), t[0])):
        return f"{len(t)} × {_mm(t[0])}"
    return " + ".join(_mm(x) for x in t)


def _holes(pos, dia) -> str:
    if len(dia) and _same(dia, np.full(len(dia), dia[0])):
        return f"{len(pos)} × Ø{_mm(dia[0])} at {', '.join(_mm(x, 1) for x in pos)} mm"
    return f"{len(pos)} holes " + ", ".join(f"Ø{_mm(d)}@{_mm(x, 1)}" for x, d in zip(pos, dia)) + " mm"


def _scalar_text(baseline, name, vb, vp) -> str:
    unit = baseline.info[name].unit if name in baseline.info else ""
    if unit == "m":
        return f"{name} {_mm(vb)} → {_mm(vp)} mm"
    return f"{name} {vb:.4g} → {vp:.4g} {unit}".rstrip()


def revert(design: DamperDesigns, baseline: DamperDesigns, group: Group) -> dict:
    """The :func:`make_batch` overrides of ``design`` with ``group`` put back to the baseline's
    values (whole arrays for holes and shims, NaN-padded by :func:`stack_overrides`)."""
    p, b = _drawing(design), _drawing(baseline)
    pos, dia, shims = p["inlet_positions"].copy(), p["inlet_diameters"].copy(), p["shim_thicknesses"].copy()
    scal = {k: v for k, v in p["params"].items()}
    outs = dict(p["outlets"])
    key = group.key
    same_count = len(pos) == len(b["inlet_positions"])
    if key == "shim stack":
        shims = b["shim_thicknesses"].copy()
    elif key == "inlet layout":
        pos, dia = b["inlet_positions"].copy(), b["inlet_diameters"].copy()
    elif key == "inlet diameters":
        dia = _base_diameters(dia, b["inlet_diameters"], same_count)
    elif key.startswith("inlet hole "):
        k = int(key.rsplit(" ", 1)[1]) - 1
        dia[k] = b["inlet_diameters"][k] if same_count else b["inlet_diameters"][0]
        if same_count:
            pos[k] = b["inlet_positions"][k]
    elif key.startswith("outlet "):
        outs[key.split(" ", 1)[1]] = b["outlets"][key.split(" ", 1)[1]]
    else:
        scal[key] = b["params"][key]
    return {"inlet_positions": pos, "inlet_diameters": dia, "shim_thicknesses": shims, "outlets": outs,
            "params": scal}


def designs_of(drawings: Sequence[dict], like: DamperDesigns) -> DamperDesigns:
    """One batch of the drawings (:func:`revert`'s form) on the options and provenance of ``like``."""
    n = len(drawings)

    def pad(key):
        k = max(1, max(len(d[key]) for d in drawings))
        a = np.full((n, k), np.nan)
        for i, d in enumerate(drawings):
            a[i, :len(d[key])] = d[key]
        return a

    over = {f: pad(f) for f in ("inlet_positions", "inlet_diameters", "shim_thicknesses")}
    for name in drawings[0]["params"]:
        over[name] = np.array([d["params"][name] for d in drawings])
    for sym in drawings[0]["outlets"]:
        over[sym] = np.array([d["outlets"][sym] for d in drawings])
    return make_batch(like, over, n=n)


#: ``check(designs) -> [[failed requirement, ...] per design]`` (empty list: every requirement met)
Check = Callable[[DamperDesigns], list[list[str]]]


def simplify(candidates: Sequence[DamperDesigns], baseline: DamperDesigns, check: Check, *,
             scalars: Sequence[str] = ("d0",)) -> list[Simplified]:
    """Each candidate (a batch of one) simplified back towards ``baseline`` (module docstring).
    The candidates are checked first: a requirement a candidate misses as drawn does not count
    against its reverts. Then every round evaluates every single-group revert of every unfinished
    candidate in one call of ``check`` and keeps, per candidate, the first that passes; a
    candidate is finished when none does. The kept groups of a finished candidate come with the
    requirements their revert broke."""
    own = [frozenset(f) for f in check(designs_of([_drawing(c) for c in candidates], baseline))]
    current = [c for c in candidates]
    reverted: list[list[Group]] = [[] for _ in candidates]
    kept: list[tuple | None] = [None] * len(candidates)
    rounds = [0] * len(candidates)
    while any(k is None for k in kept):
        tries = []  # (candidate, group, drawing)
        for c, d in enumerate(current):
            if kept[c] is not None:
                continue
            groups = changed_groups(d, baseline, scalars=scalars)
            if not groups:
                kept[c] = ()
            tries += [(c, g, revert(d, baseline, g)) for g in groups]
        if not tries:
            break
        fails = check(designs_of([t[2] for t in tries], baseline))
        by_candidate: dict[int, list] = {}
        for (c, g, drawing), f in zip(tries, fails):
            by_candidate.setdefault(c, []).append((g, drawing, tuple(r for r in f if r not in own[c])))
        for c, results in by_candidate.items():
            rounds[c] += 1
            passing = [(g, drawing) for g, drawing, f in results if not f]
            if passing:
                g, drawing = passing[0]
                current[c] = designs_of([drawing], baseline)
                reverted[c].append(g)
            else:
                kept[c] = tuple((g, f) for g, _, f in results)
    return [Simplified(current[c], tuple(reverted[c]), tuple(kept[c] or ()), rounds[c], tuple(sorted(own[c])))
            for c in range(len(candidates))]


# --- families -------------------------------------------------------------------------------
def open_area_schedules(designs: DamperDesigns, x: np.ndarray) -> np.ndarray:
    """Extension open area d0 + inlet holes not yet covered at each x [m^2], (designs, len(x)):
    the step coverage of eq. (12) (a hole is open while x is below the x at which it is covered)."""
    pos, dia = designs.inlet_positions, designs.inlet_diameters
    hole = np.where(np.isfinite(pos), np.pi / 4 * np.nan_to_num(dia) ** 2, 0.0)
    open_ = x[None, None, :] < np.where(np.isfinite(pos), pos, -np.inf)[:, :, None]
    return np.pi / 4 * designs.params["d0"][:, None] ** 2 + (hole[:, :, None] * open_).sum(axis=1)


def family_distance(designs: DamperDesigns) -> np.ndarray:
    """Pairwise family distance (n, n) [1] of a batch: root-sum-square of the RMS over the stroke
    of ln(A_i(x) / A_j(x)) (:func:`open_area_schedules`) and of ln(K_i / K_j), K = sum of h^3 of
    the shim stack. Below :data:`FAMILY_DISTANCE`: one family."""
    half = float(np.max(designs.params["s_a"])) / 2.0
    x = np.linspace(-half, half, _X_POINTS)
    la = np.log(open_area_schedules(designs, x))
    k = np.log(np.nansum(designs.shim_thicknesses ** 3, axis=1))
    area = np.sqrt(np.mean((la[:, None, :] - la[None, :, :]) ** 2, axis=2))
    return np.sqrt(area ** 2 + (k[:, None] - k[None, :]) ** 2)


def pick_families(distance: np.ndarray, threshold: float = FAMILY_DISTANCE) -> tuple[list[int], np.ndarray]:
    """Leader clustering of candidates ranked best first: a candidate leads a new family when its
    distance to every leader so far is at least ``threshold`` (so the leaders are pairwise at
    least ``threshold`` apart, the best of each family first). Returns (leaders, family of each
    candidate = index into leaders of its nearest leader)."""
    leaders: list[int] = []
    for i in range(len(distance)):
        if all(distance[i, j] >= threshold for j in leaders):
            leaders.append(i)
    family = np.argmin(distance[:, leaders], axis=1) if leaders else np.zeros(len(distance), int)
    return leaders, family
