"""Designed static equilibrium of the EN 50318 and 2015 benchmark catenaries."""

from __future__ import annotations

import numpy as np
import pytest

from workbench.catenary import Catenary, load_parameter_set
from workbench.catenary.parameter_sets import parabolic_presag
from workbench.errors import InputError


@pytest.mark.parametrize("name", ["en50318", "benchmark2015"])
def test_contact_wire_at_designed_height_and_presag(name):
    cat = Catenary.from_parameters(name, element_size_m=0.25)
    p = cat.parameters
    design = p.contact_wire_height_m - np.tile(p.presag_at_droppers_m, p.n_spans)
    # prescribed in the design solve: holds to round-off (1 micrometre is a generous bound)
    np.testing.assert_allclose(cat.static.contact_wire_height_m[cat.dropper_nodes], design, atol=1e-6)
    # and the Hermite interpolation used by the contact sees the same heights
    np.testing.assert_allclose(cat.contact_wire_static_height(cat.dropper_positions_m), design, atol=1e-6)
    # messenger at the support height at every support
    np.testing.assert_allclose(
        cat.static.messenger_height_m[cat.support_nodes], p.contact_wire_height_m + p.encumbrance_m, atol=1e-9
    )
    s = cat.static
    np.testing.assert_allclose(
        s.dropper_length_m, s.messenger_height_m[cat.dropper_nodes] - s.contact_wire_height_m[cat.dropper_nodes],
        atol=1e-12
    )
    assert np.all(s.dropper_length_m > 0.3) and np.all(s.dropper_tension_N > 0)


@pytest.mark.parametrize("name", ["en50318", "benchmark2015"])
@pytest.mark.parametrize("hold", [False, True])
def test_support_reactions_carry_the_total_weight(name, hold):
    cat = Catenary.from_parameters(name, element_size_m=0.25, steady_arms_hold_design_height=hold)
    s = cat.static
    reactions = (s.messenger_support_reaction_N.sum() + s.contact_wire_anchor_reaction_N.sum()
                 + s.steady_arm_reaction_N.sum())
    assert reactions == pytest.approx(s.total_weight_N, rel=1e-9)
    p = cat.parameters
    at_supports = s.contact_wire_height_m[cat.support_nodes[1:-1]]
    if hold:
        np.testing.assert_allclose(at_supports, p.contact_wire_height_m, atol=1e-9)
        assert np.all(s.steady_arm_reaction_N > 0)
    else:
        # hanging freely between the droppers either side of a support: below the design height
        assert np.all(at_supports < p.contact_wire_height_m - 1e-3)
        assert np.all(s.steady_arm_reaction_N == 0)
    # the droppers carry the contact wire's weight (less what its anchors hold)
    p = cat.parameters
    cw_weight = p.gravity_m_per_s2 * (
        p.contact_wire.mass_per_length_kg_per_m * p.length_m
        + cat.dropper_nodes.size * p.dropper_clamp_mass_contact_kg
        + 0.5 * p.dropper_mass_per_length_kg_per_m * s.dropper_length_m.sum()
    )
    cw_reactions = s.dropper_tension_N.sum() + s.contact_wire_anchor_reaction_N.sum() + s.steady_arm_reaction_N.sum()
    assert cw_reactions == pytest.approx(cw_weight, rel=1e-9)


@pytest.mark.parametrize("presag_mid_span_m", [0.0, 0.055])
def test_contact_wire_sags_like_a_tensioned_beam_between_droppers(presag_mid_span_m):
    """Between two droppers (6.5 m apart) the wire hangs under its own weight.

    The string sag is ``q a^2 / (8 T)``; bending stiffness lowers it by ``8/(lam a)^2`` (0.2 %)
    with hinged ends, by ``4 tanh(lam a/4)/(lam a)`` (6 %) with clamped ends, ``lam = sqrt(T/EI)``.
    The wire is continuous over a dropper, so the sag lies between the two. Without pre-sag and
    with equal dropper spacing either side the wire is level over the droppers (zero slope by
    symmetry): the sag is the clamped one (to 1e-4, the spacing is not equal at the span's ends).
    With a pre-sag the wire has a slope there and the sag lies strictly between the bounds.
    """
    p0 = load_parameter_set("en50318").catenary
    cat = Catenary.from_parameters("en50318", element_size_m=0.125,
                                   presag_at_droppers_m=parabolic_presag(p0.dropper_positions_m, presag_mid_span_m))
    p = cat.parameters
    a, b = 240.0 + 23.5, 240.0 + 30.0
    chord = 0.5 * (cat.contact_wire_static_height([a])[0] + cat.contact_wire_static_height([b])[0])
    sag = chord - cat.contact_wire_static_height([0.5 * (a + b)])[0]
    q = p.contact_wire.mass_per_length_kg_per_m * p.gravity_m_per_s2
    T, EI, span = p.contact_wire.tension_N, p.contact_wire.bending_stiffness_N_m2, b - a
    lam = np.sqrt(T / EI)
    string = q * span**2 / (8 * T)
    clamped = string - q * span / (2 * T * lam) * np.tanh(lam * span / 4)
    if presag_mid_span_m == 0.0:
        assert sag == pytest.approx(clamped, rel=1e-3)  # the string bound is 6 % away
    else:
        assert clamped * (1 + 1e-3) < sag < string


def test_elasticity_is_symmetric_and_largest_mid_span(en50318):
    x0 = 240.0
    x = x0 + np.array([0.0, 5.0, 15.0, 30.0, 45.0, 55.0, 60.0])
    e = en50318.static_elasticity(x)
    np.testing.assert_allclose(e, e[::-1], rtol=1e-6)
    assert e[3] == pytest.approx(e.max())
    assert 0.2e-3 < e.min() and e.max() < 1e-3  # 0.2-1 mm/N: the range of real catenaries


def test_encumbrance_does_not_change_en50318_dynamics():
    """Massless droppers of given stiffness: the encumbrance only changes dropper lengths."""
    a = Catenary.from_parameters("en50318", element_size_m=1.0)
    b = Catenary.from_parameters("en50318", element_size_m=1.0, encumbrance_m=1.6)
    assert abs(a.K - b.K).max() == 0 and abs(a.M - b.M).max() == 0
    np.testing.assert_allclose(a.static.dropper_tension_N, b.static.dropper_tension_N)
    np.testing.assert_allclose(b.static.dropper_length_m - a.static.dropper_length_m, 0.4)


def test_bad_design_is_refused():
    with pytest.raises(InputError, match="encumbrance"):
        Catenary.from_parameters("en50318", element_size_m=1.0, encumbrance_m=0.3)
    with pytest.raises(InputError, match="unknown catenary parameter 'encumberance'; did you mean 'encumbrance_m'"):
        Catenary.from_parameters("en50318", encumberance=1.0)
    with pytest.raises(InputError, match="element_size_m"):
        Catenary.from_parameters("en50318", element_size_m=0.0)


def test_parameter_sets_mark_every_value():
    for name in ("en50318", "benchmark2015"):
        ps = load_parameter_set(name)
        assert set(ps.provenance["mark"]) <= {"[2]", "[1]", "[?]"}
        assumed = set(ps.provenance.loc[ps.provenance["mark"] == "[?]", "key"])
        notes = ps.provenance.loc[ps.provenance["mark"] == "[?]", "note"]
        assert all(notes.str.len() > 0), "an assumption needs a reason"
        if name == "en50318":
            assert {"catenary.encumbrance_m", "pantograph.uplift", "analysis.central_spans"} <= assumed
            assert ps.acceptance is not None and ps.acceptance.shape == (8, 4)
        else:
            assert ps.acceptance is None


def test_unknown_parameter_set_suggests_names(tmp_path):
    with pytest.raises(InputError, match="did you mean 'en50318'"):
        load_parameter_set("en5318")
    bad = tmp_path / "bad.yaml"
    bad.write_text("catenary:\n  span_lenght_m: {value: 60, unit: m, mark: '[1]'}\n")
    with pytest.raises(InputError, match="did you mean 'span_length_m'"):
        load_parameter_set(bad)
    bad.write_text("catenary:\n  span_length_m: {value: 60, unit: m}\n")
    with pytest.raises(InputError, match="'mark' must be one of"):
        load_parameter_set(bad)
