"""Benchmark: does the redesign search sign off whatever its seed?

Run:  python benchmarks/bench_redesign_seeds.py [--target shipped|stiff|all] [--seeds 10] [--first 1]
      [--seed-list 3,5,8] [--out benchmarks/results/redesign_seeds.md] [--trials N] [--study FILE]

Runs a redesign study (the shipped ``studies/j6h36_redesign.yaml``, or ``studies/j6h36_redesign_stiff.yaml``
on the second target envelope ``studies/data/j6h36_redesign_stiff_envelope.csv``) from seeds other
than the one it ships with (``--seeds N`` seeds ``first .. first+N-1``, or ``--seed-list``), each as
a user would run it: the study file with only its ``seed:`` line changed, its own journal in a
temporary folder, the whole study including the report. Prints per run: signed off or not (P1 meets
every limit and its sequential yield interval lies at or above the sign-off yield), P1's worst
envelope margin at full resolution (fraction of the band width, negative outside), its yield with
the Wilson interval and the copies it took, its number of changes from the baseline, what ended the
search, and the wall time; then the share signed off per target. With ``--out`` the table is also
written as Markdown (for the README). Each run takes minutes: not a test.
"""

from __future__ import annotations

import argparse
import math
import re
import sys
import tempfile
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))

TARGETS = {"shipped": ROOT / "studies" / "j6h36_redesign.yaml",
           "stiff": ROOT / "studies" / "j6h36_redesign_stiff.yaml"}
COLUMNS = ("target", "seed", "signed off", "worst envelope margin [1]", "yield [%]", "interval [%]", "copies",
           "decision", "changes", "ended by", "wall [s]")


def study_text(path: Path, seed: int, storage: Path, trials: int | None) -> str:
    """The study file with its seed (and, if given, its trial budget) changed, its data paths made
    absolute and its journal in ``storage``."""
    text = path.read_text()
    text, n = re.subn(r"(?m)^seed:\s*\S+", f"seed: {seed}", text)
    if n != 1:
        raise SystemExit(f"{path}: expected one top-level `seed:` line, found {n}")
    text = text.replace("csv: data/", f"csv: {path.parent / 'data'}/")
    text = re.sub(r"(?m)^(\s*)storage: null", rf"\g<1>storage: {storage}", text)
    if trials is not None:
        text = re.sub(r"(?m)^(\s*)trials: \d+", rf"\g<1>trials: {trials}", text, count=1)
    return text


def one_run(target: str, seed: int, trials: int | None) -> dict:
    from workbench.studies import execute_study
    from workbench.studies.optimize.summary import signed_off, yield_decision

    with tempfile.TemporaryDirectory() as tmp:
        tmp = Path(tmp)
        study = tmp / TARGETS[target].name
        study.write_text(study_text(TARGETS[target], seed, tmp / "bench.journal", trials))
        t0 = time.perf_counter()
        outcome = execute_study(study, tmp / "report")
        wall = time.perf_counter() - t0
    res = outcome.result
    row = {"target": target, "seed": seed, "signed off": "no", "worst envelope margin [1]": math.nan,
           "yield [%]": math.nan, "interval [%]": "", "copies": 0, "decision": "", "changes": "",
           "ended by": res.stop_reason, "wall [s]": round(wall, 1)}
    if not res.proposal_labels:
        return row
    p1 = res.proposal_labels[0]
    row["signed off"] = "yes" if signed_off(res) else "no"
    props = res.proposals
    mine = props[props["design"].str.startswith(f"{p1} ")]
    if len(mine) and "envelope_margin" in mine:
        row["worst envelope margin [1]"] = round(float(mine["envelope_margin"].iloc[0]), 4)
    y = yield_decision(res, p1)
    if y is not None:
        row.update({"yield [%]": round(100 * y["yield"], 2),
                    "interval [%]": f"{100 * y['yield_low']:.1f}-{100 * y['yield_high']:.1f}",
                    "copies": int(y["samples"]), "decision": y.get("decision", "")})
    fam = res.families
    if len(fam) and "proposal" in fam:
        lead = fam[fam["proposal"] == 0]
        if len(lead):
            row["changes"] = int(lead["changes"].iloc[0])
    return row


def markdown(rows: list[dict], command: str) -> str:
    lines = [f"Measured by `{command}` on this machine (wall time of the whole study, report included).", "",
             "| " + " | ".join(COLUMNS) + " |", "|" + "---|" * len(COLUMNS)]
    lines += ["| " + " | ".join(str(r[c]) for c in COLUMNS) + " |" for r in rows]
    lines.append("")
    for target in dict.fromkeys(r["target"] for r in rows):
        mine = [r for r in rows if r["target"] == target]
        n = sum(r["signed off"] == "yes" for r in mine)
        lines.append(f"- {target}: signed off from {n} of {len(mine)} seeds; wall time "
                     f"{min(r['wall [s]'] for r in mine):.0f}-{max(r['wall [s]'] for r in mine):.0f} s.")
    return "\n".join(lines) + "\n"


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--target", default="all", choices=[*TARGETS, "all"])
    ap.add_argument("--seeds", type=int, default=None, help="how many seeds (default 10 shipped, 5 stiff)")
    ap.add_argument("--first", type=int, default=1, help="the first seed of --seeds")
    ap.add_argument("--seed-list", default=None, help="comma-separated seeds instead of --seeds/--first")
    ap.add_argument("--trials", type=int, default=None, help="override search.trials (default: the study's)")
    ap.add_argument("--out", type=Path, default=None, help="write the table as Markdown to this file")
    ap.add_argument("--study", type=Path, default=None,
                    help="run this study file instead (its data paths relative to it), labelled by its stem")
    args = ap.parse_args(argv)
    targets = list(TARGETS) if args.target == "all" else [args.target]
    if args.study is not None:
        TARGETS[args.study.stem] = args.study.resolve()
        targets = [args.study.stem]
    rows = []
    for target in targets:
        if args.seed_list:
            seeds = [int(s) for s in args.seed_list.split(",") if s.strip()]
        else:
            count = args.seeds if args.seeds is not None else (5 if target == "stiff" else 10)
            seeds = list(range(args.first, args.first + count))
        for seed in seeds:
            r = one_run(target, seed, args.trials)
            rows.append(r)
            print("  ".join(f"{c}={r[c]}" for c in COLUMNS), flush=True)
            if args.out is not None:  # after every run: a cut-off benchmark keeps what it measured
                args.out.parent.mkdir(parents=True, exist_ok=True)
                args.out.write_text(markdown(rows, "python benchmarks/bench_redesign_seeds.py "
                                                   + " ".join(argv if argv is not None else sys.argv[1:])))
    print(markdown(rows, "bench_redesign_seeds.py"))
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
