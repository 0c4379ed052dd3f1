"""Run every shipped study and record a hash of each CSV table it writes.

Used to check that a refactoring leaves the tables byte-identical:

    python tools/table_snapshot.py --out /tmp/before.json            # on the old code
    python tools/table_snapshot.py --out /tmp/after.json --compare /tmp/before.json

Each study runs in a scratch folder (reports and runs land there, not in the checkout).
"""

from __future__ import annotations

import argparse
import hashlib
import json
import os
import subprocess
import sys
import tempfile
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]


def snapshot(studies: list[Path], keep: Path | None) -> dict[str, dict[str, str]]:
    out: dict[str, dict[str, str]] = {}
    for study in studies:
        work = Path(tempfile.mkdtemp(prefix="snapshot-")) if keep is None else keep / study.stem
        work.mkdir(parents=True, exist_ok=True)
        report = work / "report"
        cmd = [sys.executable, "-m", "workbench.cli", "run", str(study), "--out", str(report)]
        proc = subprocess.run(cmd, cwd=work, capture_output=True, text=True,
                              env={**os.environ, "PYTHONPATH": str(ROOT)})
        if proc.returncode != 0:
            out[study.name] = {"__error__": proc.stderr[-2000:]}
            print(f"{study.name}: FAILED\n{proc.stderr[-2000:]}", file=sys.stderr)
            continue
        out[study.name] = {str(p.relative_to(report)): hashlib.sha256(p.read_bytes()).hexdigest()
                           for p in sorted(report.rglob("*.csv"))}
        print(f"{study.name}: {len(out[study.name])} tables", file=sys.stderr)
    return out


def compare(before: dict, after: dict) -> list[str]:
    lines = []
    for study in sorted(after):  # the studies run this time
        b, a = before.get(study, {}), after.get(study, {})
        for table in sorted(set(b) | set(a)):
            if table not in a:
                lines.append(f"{study}: {table} no longer written")
            elif table not in b:
                lines.append(f"{study}: {table} new")
            elif a[table] != b[table]:
                lines.append(f"{study}: {table} changed")
    return lines


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--out", type=Path, required=True)
    ap.add_argument("--compare", type=Path)
    ap.add_argument("--keep", type=Path, help="keep each study's report under this folder")
    ap.add_argument("studies", nargs="*", type=Path)
    args = ap.parse_args()
    studies = args.studies or sorted((ROOT / "studies").glob("*.yaml"))
    result = snapshot([s.resolve() for s in studies], args.keep)
    args.out.write_text(json.dumps(result, indent=1, sort_keys=True))
    if args.compare:
        diff = compare(json.loads(args.compare.read_text()), result)
        print("\n".join(diff) if diff else "all tables byte-identical")
        return 1 if diff else 0
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
