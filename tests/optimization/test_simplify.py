"""Minimal proposals (greedy revert to the baseline, group by group) and families of drawings."""

import numpy as np
import pytest

from workbench.damper import make_batch, reference_design
from workbench.optimization.simplify import (
    FAMILY_DISTANCE,
    changed_groups,
    designs_of,
    family_distance,
    pick_families,
    revert,
    simplify,
)


def _design(d0=0.6e-3, pos=None, dia=None, shims=None):
    base = reference_design()
    over = {"d0": d0}
    if pos is not None:
        over["inlet_positions"] = np.array([pos])
        over["inlet_diameters"] = np.array([dia])
    if shims is not None:
        over["shim_thicknesses"] = np.array([shims])
    return make_batch(base, over, n=1)


BASE_POS = [float(p) for p in np.sort(reference_design().inlet_positions[0])]


def test_changed_groups_name_every_difference_and_a_revert_puts_it_back():
    base = reference_design()
    pos = list(BASE_POS)
    pos[2] += 0.5e-3
    dia = [1.1e-3] * 4 + [0.8e-3, 0.8e-3]
    cand = _design(d0=0.65e-3, pos=pos, dia=dia, shims=[5e-4, 5e-4, 4e-4, 1e-4])
    keys = [g.key for g in changed_groups(cand, base)]
    assert keys == ["shim stack", "d0", "inlet layout", "inlet diameters", "inlet hole 3", "inlet hole 5",
                    "inlet hole 6"]
    # the parts of the layout are not changes of their own
    assert [g.part_of for g in changed_groups(cand, base)][3:] == ["inlet layout"] * 4
    # one diameter changed: no separate "inlet diameters" group (it would be that hole's)
    one = _design(d0=0.6e-3, pos=BASE_POS, dia=[1.1e-3] * 5 + [0.8e-3])
    assert [g.key for g in changed_groups(one, base)] == ["inlet layout", "inlet hole 6"]
    assert changed_groups(base, base) == []
    for g in changed_groups(cand, base):
        back = designs_of([revert(cand, base, g)], base)
        left = [h.key for h in changed_groups(back, base)]
        assert g.key not in left
        if g.key == "inlet layout":  # the whole layout back: no hole differs any more
            assert not any(k.startswith("inlet") for k in left)
        else:
            assert "d0" in left or g.key == "d0"


def _toy_check(needs):
    """A check that fails a drawing without the changes in ``needs`` ({group key: requirement})."""
    base = reference_design()

    def check(designs):
        out = []
        for i in range(len(designs)):
            keys = {g.key for g in changed_groups(designs[i], base)}
            out.append([req for key, req in needs.items() if key not in keys])
        return out

    return check


def test_simplify_keeps_exactly_the_changes_a_requirement_needs_and_says_which():
    base = reference_design()
    pos = list(BASE_POS)
    pos[2] += 0.5e-3
    cand = _design(d0=0.65e-3, pos=pos, dia=[1.1e-3] * 6, shims=[5e-4, 5e-4, 4e-4, 1e-4])
    # d0 and the moved hole are needed; the shim stack is not
    (s,) = simplify([cand], base, _toy_check({"d0": "envelope ext", "inlet hole 3": "yield"}))
    kept = {g.key: reqs for g, reqs in s.kept}
    assert set(kept) == {"d0", "inlet layout", "inlet hole 3"}
    assert kept["d0"] == ("envelope ext",) and kept["inlet hole 3"] == ("yield",)
    assert [g.key for g in s.reverted] == ["shim stack"]
    assert s.change_count == 2  # d0 and the inlet layout (hole 3 is a part of it)
    # 1-minimal: the result's every single revert breaks a requirement
    check = _toy_check({"d0": "envelope ext", "inlet hole 3": "yield"})
    for g in changed_groups(s.design, base):
        assert check(designs_of([revert(s.design, base, g)], base))[0]
    np.testing.assert_allclose(s.design.shim_thicknesses[0][np.isfinite(s.design.shim_thicknesses[0])], 5e-4)


def test_a_candidate_nothing_needs_goes_back_to_the_baseline():
    base = reference_design()
    cand = _design(d0=0.7e-3, shims=[3e-4, 3e-4])
    (s,) = simplify([cand], base, _toy_check({}))
    assert s.change_count == 0 and changed_groups(s.design, base) == []


def test_families_separate_layouts_and_join_one_drill_step():
    pos = list(BASE_POS)
    a = _design(d0=0.62e-3, pos=pos, dia=[0.60e-3] * 6)
    b = _design(d0=0.62e-3, pos=pos, dia=[0.60e-3] * 5 + [0.55e-3])          # one hole a drill step smaller
    moved = [p + 2.0e-3 for p in pos]
    c = _design(d0=0.62e-3, pos=moved, dia=[0.60e-3] * 6)                     # the layout 2 mm later
    d = _design(d0=0.62e-3, pos=pos, dia=[0.60e-3] * 6, shims=[3e-4] * 5)     # a much softer stack
    from workbench.optimization import stack_designs

    dist = family_distance(stack_designs([a, b, c, d]))
    np.testing.assert_allclose(dist, dist.T)
    assert np.all(np.diag(dist) == 0.0)
    assert dist[0, 1] < FAMILY_DISTANCE < min(dist[0, 2], dist[0, 3])
    # ln(K) of 5 x 0.3 mm against 5 x 0.5 mm: 3 ln(5/3)
    assert dist[0, 3] == pytest.approx(3 * np.log(5 / 3), rel=1e-9)
    leaders, family = pick_families(dist)
    assert leaders == [0, 2, 3] and list(family) == [0, 0, 1, 2]
    assert all(dist[i, j] >= FAMILY_DISTANCE for i in leaders for j in leaders if i != j)
