"""The paper's three claims, decided from the run tables with the study's thresholds (numbers only)."""

from __future__ import annotations

import numpy as np
import pandas as pd

VERDICTS = ("reproduced", "partly", "not reproduced")


def _verdict(ok: bool, partly: bool) -> str:
    return VERDICTS[0] if ok else (VERDICTS[1] if partly else VERDICTS[2])


def raising_claim(lin: pd.Series, non: pd.Series, th: dict) -> dict:
    """Claim 1, "softer first contact without prolonging the raising time", from two raising rows."""
    impact = non.impact_force_N / lin.impact_force_N
    contact = non.time_to_contact_s / lin.time_to_contact_s
    settle = non.settle_time_s / lin.settle_time_s
    softer = bool(impact <= th["softer_impact_ratio"])
    # NaN (a design that did not settle within the run) fails the comparison
    not_longer = bool(np.all(np.asarray([contact, settle]) <= th["raising_time_ratio"]))
    return {"verdict": _verdict(softer and not_longer, softer or not_longer), "impact_ratio": impact,
            "contact_time_ratio": contact, "settle_time_ratio": settle}


def lowering_claim(lin: pd.Series, non: pd.Series, th: dict) -> dict:
    """Claim 3, "lowering time reduced by nearly a half", from two lowering rows."""
    ratio = non.lowering_time_s / lin.lowering_time_s
    halved = bool(th["half_low"] <= ratio <= th["half_high"])
    return {"verdict": _verdict(halved, bool(ratio < 1.0)), "lowering_time_ratio": ratio}


def operation_claim(speeds: pd.DataFrame, th: dict) -> dict:
    """Claim 2, "better contact quality", at every speed of ``speeds`` (rows per speed and damper).

    Better at a speed: a standard deviation at most ``contact_std_ratio`` of the linear damper's,
    at least ``in_band_gain_points`` more of the time in the normal band and an actual maximum at
    most ``actual_max_ratio`` of the linear one's. Reproduced: all three at every speed; partly:
    all three at some speed, or at least half of all the criteria; else not reproduced (a single
    criterion met by a margin at one speed is not "better contact quality"). Returns the verdict, the count of
    criteria met and, per speed, the three measures (``std_ratio@<v>``, ...).
    """
    out, met, total, any_speed = {}, 0, 0, False
    for v, g in speeds.groupby("speed_km_h", sort=True):
        r = g.set_index("damper")
        std = r.loc["nonlinear", "std_N"] / r.loc["linear", "std_N"]
        gain = r.loc["nonlinear", "in_band_percent"] - r.loc["linear", "in_band_percent"]
        peak = r.loc["nonlinear", "actual_max_N"] / r.loc["linear", "actual_max_N"]
        ok = [std <= th["contact_std_ratio"], gain >= th["in_band_gain_points"], peak <= th["actual_max_ratio"]]
        met, total, any_speed = met + int(sum(ok)), total + 3, any_speed or all(ok)
        out[f"std_ratio@{v:g}"], out[f"in_band_gain_points@{v:g}"], out[f"actual_max_ratio@{v:g}"] = std, gain, peak
    return {"verdict": _verdict(met == total, any_speed or 2 * met >= total), "criteria_met": met, "criteria_total": total, **out}


def decide_claims(raise_tab: pd.DataFrame, lower_tab: pd.DataFrame, speeds_tab: pd.DataFrame, th: dict,
                  exhaust: str) -> pd.DataFrame:
    """One row per claim (``claim`` 1-3, ``verdict`` and its measures); claim 3 on ``exhaust``."""
    r = raise_tab.set_index("damper")
    lo = lower_tab[lower_tab["exhaust"] == exhaust].set_index("damper")
    rows = [{"claim": 1, **raising_claim(r.loc["linear"], r.loc["nonlinear"], th)},
            {"claim": 2, **operation_claim(speeds_tab, th)},
            {"claim": 3, **lowering_claim(lo.loc["linear"], lo.loc["nonlinear"], th)}]
    return pd.DataFrame(rows)
