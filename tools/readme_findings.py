"""The README's "What the shipped studies find", generated from the shipped studies' report tables.

Every number of those bullets is read from a CSV table a shipped study's report wrote under
``reports/<study>/`` (full precision); ``docs/findings.md.j2`` holds the prose with a placeholder for
each number; the filled text goes to ``docs/findings.md``, which the README embeds as a generated block
(``tools/readme_blocks.py``). ``docs/findings.json`` records the values, the model fingerprint
(:mod:`workbench.fingerprint`) and the sha256 of each study file they came from::

    workbench run studies/<study>.yaml ...      # each study of STUDIES (reports/ under the current folder)
    python tools/readme_findings.py             # read reports/, write docs/findings.{json,md} and README.md
    python tools/readme_findings.py --render    # only re-render docs/findings.md from docs/findings.json
    python tools/readme_findings.py --check     # exit 1 if findings.md, the fingerprint or a study file is stale

``tests/test_readme_findings.py`` runs the checks and re-runs the characteristic study against the
stored numbers.
"""

from __future__ import annotations

import argparse
import hashlib
import importlib.util
import json
import math
import sys
from pathlib import Path

import pandas as pd

ROOT = Path(__file__).resolve().parents[1]
TEMPLATE = ROOT / "docs" / "findings.md.j2"
MARKDOWN = ROOT / "docs" / "findings.md"
RECORD = ROOT / "docs" / "findings.json"
REGENERATE = ("run the shipped studies (workbench run studies/<study>.yaml for each study in "
              "tools/readme_findings.py STUDIES) and then python tools/readme_findings.py")


def _csv(folder: Path, name: str) -> pd.DataFrame:
    path = folder / f"{name}.csv"
    if not path.exists():
        raise SystemExit(f"readme_findings: {path} is missing; run the study first ({REGENERATE})")
    return pd.read_csv(path)


def _row(df: pd.DataFrame, column: str, value) -> pd.Series:
    hit = df[df[column] == value]
    if len(hit) != 1:
        raise SystemExit(f"readme_findings: expected one row with {column} = {value!r}, found {len(hit)}")
    return hit.iloc[0]


# ---------------------------------------------------------------------------------------------
# one reader per study: {placeholder: value} from its report tables
def characteristic(folder: Path) -> dict:
    loop = _csv(folder, "loop_figures").set_index("metric")
    sweep = _csv(folder, "fv_characteristic")
    params = _csv(folder, "parameters").set_index("name")
    over = sweep[sweep["above_rated_pressure"].astype(bool)]
    under_above = sweep[~sweep["above_rated_pressure"].astype(bool)]["velocity_amplitude_m_s"]
    first_over = float(over["velocity_amplitude_m_s"].min()) if len(over) else math.nan
    if len(under_above) and float(under_above.max()) > first_over:
        first_over = math.nan  # "every sweep velocity from ... up" no longer holds: the sentence must change
    return {
        "open_holes_N": loop.loc["open_holes_force", "dynamic"],
        "peak_N": loop.loc["peak_extension_force", "dynamic"],
        "peak_x_m": loop.loc["cushion_peak_position", "dynamic"],
        "peak_qs_N": loop.loc["peak_extension_force", "quasi_static"],
        "peak_qs_x_m": loop.loc["cushion_peak_position", "quasi_static"],
        "plateau_N": loop.loc["compression_plateau", "dynamic"],
        "max_pressure_Pa": loop.loc["max_pressure", "dynamic"],
        "rated_ratio": loop.loc["rated_pressure_ratio", "dynamic"],
        "rated_Pa": float(params.loc["rated_pressure", "value"]),
        "first_over_v_m_s": first_over,
    }


def ce_identification(folder: Path) -> dict:
    ce = _csv(folder, "ce")
    cw = _csv(folder, "cw")
    plate = ce[(ce["source"] == "Kirchhoff plate theory") & (ce["decay shape (flat_at)"] == "peak")
               & (ce["uniform reference"] == "whole_face")]
    paper = ce[ce["source"].str.startswith("paper")]
    cw_plate = cw[(cw["source"] == "Kirchhoff plate theory") & cw["uniform pressure over"].str.contains("whole")]
    cw_table = cw[cw["source"].str.startswith("table")]
    return {
        "ce_plate": float(plate["Ce"].iloc[0]),
        "ce_paper": float(paper["Ce"].iloc[0]),
        "cw_ratio": float(cw_plate["Cw_m4"].iloc[0] / cw_table["Cw_m4"].iloc[0]),
    }


def calibrate(folder: Path) -> dict:
    diag = _csv(folder, "residual_diagnostics")
    diag = diag[diag["solver"] == "dynamic"]
    loo = _csv(folder, "leave_one_out")
    forms = _csv(folder, "model_forms")
    truth = _csv(folder, "recovery_against_known_truth")
    tests = _csv(folder, "tests").set_index("test_id")
    own, single = loo[loo["solver"] == "dynamic"], loo[loo["solver"] == "dynamic_single_pressure"]
    worst = single.loc[single["prediction_over_noise"].idxmax()]
    return {
        "rms_lo": diag["rms_over_noise"].min(),
        "rms_hi": diag["rms_over_noise"].max(),
        "no_structure": float(not diag["structured"].astype(bool).any()),
        "loo_worst": own["prediction_over_noise"].max(),
        "two_chamber_first": float(_row(forms, "solver", "dynamic")["rank"] == 1),
        "single_delta_aic": _row(forms, "solver", "dynamic_single_pressure")["delta_aic"],
        "single_loo_worst": worst["prediction_over_noise"],
        "single_loo_worst_v_m_s": tests.loc[worst["test_id"], "velocity_amplitude_m_s"],
        "truth_inside": float(truth["true_inside_jacobian_interval"].astype(bool).all()),
    }


def redesign(folder: Path) -> dict:
    trials = _csv(folder, "trials")
    stats = _csv(folder, "search_stats").iloc[0]
    props = _csv(folder, "proposals")
    sign = _csv(folder, "signoff").set_index("criterion")
    names = list(props["design"])
    base = props.iloc[0]
    found = [n for n in names[1:] if n.startswith("P")]
    out = {"sampler_trials": float(trials["origin"].isin(["sampler", "convex_seed"]).sum()),
           "search_wall_s": stats["wall_s"], "proposals": float(len(found)),
           "base_d0_m": base["d0_mm"] / 1e3, "base_shims": base["shims"],
           "base_shim_m": float(str(base["shim_thicknesses_mm"]).split()[0]) / 1e3,
           "base_peak_N": sign.loc["peak extension force at v010 (worst condition)", "baseline"],
           "base_pressure_Pa": base["max_pressure_Pa"],
           "base_lowering_s": sign.loc["lowering: time to the stops", "baseline"],
           "base_touchdown_m_s": sign.loc["touchdown velocity (worst condition)", "baseline"],
           "base_plateau_N": sign.loc["compression plateau at v010 (worst condition)", "baseline"],
           "plateau_floor_N": sign.loc["compression plateau at v010 (worst condition)", "limit_min"],
           "pressure_limit_Pa": sign.loc["peak chamber pressure at v010 (worst condition)", "limit_max"]}
    for k, name in enumerate(found, start=1):
        row = props[props["design"] == name].iloc[0]
        label = name.split()[0]
        pos = [float(v) / 1e3 for v in str(row["inlet_positions_mm"]).split()]
        dia = [float(v) / 1e3 for v in str(row["inlet_diameters_mm"]).split()]
        same_shims = (row["shims"] == base["shims"]) and (row["shim_thicknesses_mm"] == base["shim_thicknesses_mm"])
        out.update({f"p{k}_d0_m": row["d0_mm"] / 1e3, f"p{k}_holes": row["inlet_holes"],
                    f"p{k}_pattern": float(len(dia) == 3 and dia[0] == dia[1] and dia[2] < dia[0] and same_shims),
                    f"p{k}_yield": row["yield [%]"] / 100, f"p{k}_yield_lo": row["yield low [%]"] / 100,
                    f"p{k}_yield_hi": row["yield high [%]"] / 100, f"p{k}_copies": row["yield copies"],
                    f"p{k}_peak_N": sign.loc["peak extension force at v010 (worst condition)", label],
                    f"p{k}_pressure_Pa": row["max_pressure_Pa"],
                    f"p{k}_lowering_s": sign.loc["lowering: time to the stops", label],
                    f"p{k}_touchdown_m_s": sign.loc["touchdown velocity (worst condition)", label],
                    f"p{k}_plateau_N": sign.loc["compression plateau at v010 (worst condition)", label]})
        out.update({f"p{k}_pos{j}_m": v for j, v in enumerate(pos, start=1)})
        out.update({f"p{k}_dia{j}_m": v for j, v in enumerate(dia, start=1)})
    return out


def sobol_raising(folder: Path) -> dict:
    unc = _csv(folder, "uncertainty").set_index("output")
    idx = _csv(folder, "sobol_indices")
    conv = _csv(folder, "sobol_convergence")
    first = idx[idx["rank"] == 1].set_index("output")["parameter"]
    st = idx.set_index(["output", "parameter"])["ST"]
    plateau = idx[idx["output"].str.startswith("compression_plateau")].sort_values("rank")
    return {
        "N": float(conv["N"].max()),
        "impact_N": unc.loc["impact_force", "q50"] * {"N": 1.0, "kN": 1e3}[unc.loc["impact_force", "unit"]],
        "impact_from_d0_not_shims": float(first["impact_force"] == "d0" and st[("impact_force", "h")]
                                          < 0.1 * st[("impact_force", "d0")]),
        "touchdown_q5_m_s": unc.loc["touchdown_velocity", "q5"],
        "touchdown_q95_m_s": unc.loc["touchdown_velocity", "q95"],
        "touchdown_d0_alone": float(first["touchdown_velocity"] == "d0" and st[("touchdown_velocity", "d0")] > 0.9),
        "shims_set_plateau": float("h" in list(plateau["parameter"][:2])
                                   and st[(plateau["output"].iloc[0], "h")] > 0.2),
    }


def pantograph_compare(folder: Path) -> dict:
    raising = _csv(folder, "raising").set_index("damper")
    lowering = _csv(folder, "lowering").set_index(["damper", "exhaust"])
    speeds = _csv(folder, "operation_speeds").pivot(index="speed_km_h", columns="damper", values="std_N")
    working = _csv(folder, "working_point")
    claims = _csv(folder, "claims")
    params = _csv(folder, "pantograph_parameters").set_index("name")
    static = float(params.loc["static_contact_force", "value"])
    verdict = {int(str(c).split(".")[0]): v for c, v in zip(claims["claim"], claims["verdict"])}
    nl = working[working["damper"] == "nonlinear"]
    std_ratio = speeds["nonlinear"] / speeds["linear"] - 1.0
    lower = {e: 1.0 - lowering.loc[("nonlinear", e), "lowering_time_s"] / lowering.loc[("linear", e), "lowering_time_s"]
             for e in ("lowering_throttle", "quick_exhaust")}
    return {
        "static_N": static,
        "contact_time_s": raising["time_to_contact_s"].min(),
        "contact_speed_lo_m_s": raising["contact_speed_m_s"].min(),
        "contact_speed_hi_m_s": raising["contact_speed_m_s"].max(),
        "impact_ratio_lo": raising["impact_force_N"].min() / static,
        "impact_ratio_hi": raising["impact_force_N"].max() / static,
        "softer_contact": 1.0 - raising.loc["nonlinear", "impact_force_N"] / raising.loc["linear", "impact_force_N"],
        "claim1": verdict[1], "claim2": verdict[2], "claim3": verdict[3],
        "shorter_throttled": lower["lowering_throttle"], "shorter_quick": lower["quick_exhaust"],
        "std_higher_lo": std_ratio.min(), "std_higher_hi": std_ratio.max(),
        "speed_lo_km_h": float(speeds.index.min()), "speed_hi_km_h": float(speeds.index.max()),
        "working_x_m": nl["x_w_mm"].iloc[0] / 1e3, "gap_m": nl["gap_to_first_hole_mm"].iloc[0] / 1e3,
        "working_point_same": float(nl["x_w_mm"].nunique() == 1 and not nl["band_reaches_first_hole"].any()),
    }


def en50318_validation(folder: Path) -> dict:
    val = _csv(folder, "en50318_validation")
    sens = _csv(folder, "en50318_sensitivity")
    params = _csv(folder, "en50318_parameters").set_index(_csv(folder, "en50318_parameters").columns[0])
    speeds = sorted(val["speed_kmh"].unique())
    if len(speeds) != 2:
        raise SystemExit(f"readme_findings: the EN 50318 findings are of two speeds, the table has {speeds}")
    out = {"uplift_N": float(params.loc["pantograph.uplift"].iloc[0]), "speed_a": speeds[0], "speed_b": speeds[1]}
    for v, speed in zip("ab", speeds):
        rows = val[val["speed_kmh"] == speed].set_index("quantity")
        out[f"checks_{v}"] = float(len(rows))
        out[f"all_pass_{v}"] = float(rows["pass"].astype(bool).all())
        out[f"mean_{v}_N"], out[f"std_{v}_N"] = rows.loc["mean_N", "value"], rows.loc["std_N", "value"]
    low = val[(val["speed_kmh"] == speeds[1]) & (val["quantity"] == "std_N")]["low"].iloc[0]
    stiff = sens[(sens["speed_kmh"] == speeds[1]) & sens["case"].str.startswith("contact_stiffness_")]
    below = stiff[stiff["std_N"] < low]
    k = below["case"].str.extract(r"contact_stiffness_(\d+)kN")[0].astype(float) * 1e3
    out.update({"stiffness_lo_N_m": k.min(), "stiffness_hi_N_m": k.max(),
                "every_stiffness_below": float(len(below) == len(stiff) > 0)})
    return out


#: placeholder prefix -> (study file stem, reader)
STUDIES = {
    "c": ("j6h36_characteristic", characteristic),
    "ce": ("j6h36_ce", ce_identification),
    "p": ("pantograph_compare", pantograph_compare),
    "en": ("en50318_validation", en50318_validation),
    "cal": ("j6h36_calibrate", calibrate),
    "r": ("j6h36_redesign", redesign),
    "sr": ("j6h36_sobol_raising", sobol_raising),
}


# ---------------------------------------------------------------------------------------------
def _n(v: float, d: int = 0) -> str:
    if not math.isfinite(v):
        raise ValueError(f"a finding is {v}: the sentence that holds it no longer fits the result")
    if d < 0:
        return f"{int(round(v, d)):,}"
    return f"{v:,.{d}f}"


FILTERS = {
    "n": _n,
    "k": lambda v, d=1: _n(v / 1e3, d),       # N -> kN
    "mm": lambda v, d=1: _n(v * 1e3, d),      # m -> mm
    "MPa": lambda v, d=0: _n(v / 1e6, d),     # Pa -> MPa
    "pct": lambda v, d=0: _n(v * 100.0, d),   # fraction -> %
}


def holds(value: float, what: str) -> str:
    """``{{ holds(x.flag, "what the sentence says") }}``: nothing if the table bears the sentence out
    (``flag`` 1), else an error naming it: a sentence the numbers no longer support is not rendered."""
    if value != 1.0:
        raise ValueError(f"the findings say {what!r}, which the study's tables no longer bear out; rewrite the "
                         f"sentence in {TEMPLATE.name}")
    return ""


def render(values: dict, template: Path = TEMPLATE) -> str:
    """The findings text: ``template`` filled with ``values`` ({prefix: {name: value}})."""
    import jinja2

    env = jinja2.Environment(undefined=jinja2.StrictUndefined, keep_trailing_newline=True, autoescape=False)
    env.filters.update(FILTERS)
    env.globals["holds"] = holds
    return env.from_string(template.read_text(encoding="utf-8")).render(**values)


def study_file(stem: str) -> Path:
    return ROOT / "studies" / f"{stem}.yaml"


def file_hash(path: Path) -> str:
    return hashlib.sha256(path.read_bytes()).hexdigest()


def model_fingerprint() -> str:
    sys.path.insert(0, str(ROOT))
    from workbench.fingerprint import model_fingerprint as fp

    return fp()


def extract(reports: Path, prefixes=None) -> dict:
    """{prefix: {name: value}} read from ``reports/<study>/`` of each study (all of :data:`STUDIES`)."""
    out = {}
    for prefix, (stem, reader) in STUDIES.items():
        if prefixes is None or prefix in prefixes:
            out[prefix] = {k: v if isinstance(v, str) else float(v) for k, v in reader(reports / stem).items()}
    return out


def record(values: dict) -> dict:
    return {"model_fingerprint": model_fingerprint(),
            "studies": {stem: {"file": f"studies/{stem}.yaml", "sha256": file_hash(study_file(stem)), "prefix": p}
                        for p, (stem, _r) in STUDIES.items()},
            "values": values}


def stored() -> dict:
    return json.loads(RECORD.read_text(encoding="utf-8"))


def problems(markdown: str | None = None, rec: dict | None = None, fingerprint: str | None = None) -> list[str]:
    """What is stale (empty: all current): ``markdown`` (default docs/findings.md) against the template
    filled with ``rec``'s values (default docs/findings.json), ``rec``'s model fingerprint against
    ``fingerprint`` (default the installed model's), and each study file's hash."""
    rec = stored() if rec is None else rec
    markdown = MARKDOWN.read_text(encoding="utf-8") if markdown is None else markdown
    fingerprint = model_fingerprint() if fingerprint is None else fingerprint
    out = []
    if render(rec["values"]) != markdown:
        out.append(f"{MARKDOWN.relative_to(ROOT)} differs from {TEMPLATE.name} filled with the values of "
                   f"{RECORD.relative_to(ROOT)} (a number edited by hand?); run python tools/readme_findings.py "
                   "--render")
    if rec["model_fingerprint"] != fingerprint:
        out.append(f"the findings were computed by another model (fingerprint {rec['model_fingerprint'][:16]}, "
                   f"this one {fingerprint[:16]}: the physics sources or the numerical libraries changed); "
                   f"{REGENERATE}")
    for s in rec["studies"].values():
        if file_hash(ROOT / s["file"]) != s["sha256"]:
            out.append(f"{s['file']} changed since the findings were computed; {REGENERATE}")
    return out


def _readme_blocks():
    spec = importlib.util.spec_from_file_location("readme_blocks", ROOT / "tools" / "readme_blocks.py")
    mod = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(mod)
    return mod


def main(argv=None) -> int:
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    g = p.add_mutually_exclusive_group()
    g.add_argument("--check", action="store_true", help="exit 1 if anything is stale")
    g.add_argument("--render", action="store_true", help="re-render docs/findings.md from docs/findings.json")
    p.add_argument("--reports", default="reports", help="the folder the studies' reports are in (default reports)")
    args = p.parse_args(argv)
    if args.check:
        found = problems()
        for line in found:
            print(f"readme_findings: {line}", file=sys.stderr)
        return 1 if found else 0
    if args.render:
        values = stored()["values"]
    else:
        values = extract(Path(args.reports))
        RECORD.write_text(json.dumps(record(values), indent=2, sort_keys=True) + "\n", encoding="utf-8")
    MARKDOWN.write_text(render(values), encoding="utf-8")
    readme = ROOT / "README.md"
    readme.write_text(_readme_blocks().filled(readme.read_text(encoding="utf-8")), encoding="utf-8")
    return 0


if __name__ == "__main__":
    sys.exit(main())
