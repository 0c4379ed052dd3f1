"""Compare the CSV tables of two report folders number by number.

For a change that moves results by round-off only (where ``table_snapshot.py``'s byte hashes
differ): every numeric column's largest absolute and relative change, text columns compared
exactly, tables present in one folder only named. Exit status 1 when a relative change exceeds
``--rtol`` (or a table, a column or a text cell differs), else 0::

    python tools/compare_tables.py /tmp/before/en50318_validation /tmp/after/en50318_validation --rtol 1e-6

``runs.csv`` (wall times) is skipped unless named with ``--include``.
"""

from __future__ import annotations

import argparse
import sys
from pathlib import Path

import numpy as np
import pandas as pd

SKIPPED = ("runs.csv",)


def compare(a: Path, b: Path, rtol: float, include=()) -> tuple[list[str], bool]:
    """Lines describing every difference, and whether all are within ``rtol``."""
    lines, ok = [], True
    names = sorted({p.name for p in a.glob("*.csv")} | {p.name for p in b.glob("*.csv")})
    for name in names:
        if name in SKIPPED and name not in include:
            continue
        fa, fb = a / name, b / name
        if not (fa.exists() and fb.exists()):
            lines.append(f"{name}: only in {a if fa.exists() else b}")
            ok = False
            continue
        A, B = pd.read_csv(fa), pd.read_csv(fb)
        if list(A.columns) != list(B.columns) or len(A) != len(B):
            lines.append(f"{name}: shape or columns differ ({A.shape} vs {B.shape})")
            ok = False
            continue
        for col in A.columns:
            x, y = A[col], B[col]
            if pd.api.types.is_numeric_dtype(x) and pd.api.types.is_numeric_dtype(y):
                x, y = x.to_numpy(float), y.to_numpy(float)
                if not np.array_equal(np.isnan(x), np.isnan(y)):
                    lines.append(f"{name} {col}: NaN in different rows")
                    ok = False
                    continue
                d = np.abs(x - y)
                if np.nanmax(d, initial=0.0) == 0.0:
                    continue
                rel = float(np.nanmax(d / np.maximum(np.abs(x), np.finfo(float).tiny)))
                lines.append(f"{name} {col}: largest change {np.nanmax(d):.3g} (relative {rel:.3g})")
                ok &= rel <= rtol
            elif not x.astype(str).equals(y.astype(str)):
                rows = np.flatnonzero(x.astype(str).to_numpy() != y.astype(str).to_numpy())
                lines.append(f"{name} {col}: text differs in rows {rows[:5].tolist()}")
                ok = False
    return lines, ok


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("before", type=Path)
    ap.add_argument("after", type=Path)
    ap.add_argument("--rtol", type=float, default=1e-6, help="largest relative change accepted (default 1e-6)")
    ap.add_argument("--include", nargs="*", default=(), help="skipped tables to compare anyway (runs.csv)")
    args = ap.parse_args(argv)
    lines, ok = compare(args.before, args.after, args.rtol, tuple(args.include))
    print("\n".join(lines) if lines else "every table identical")
    print(f"{'within' if ok else 'NOT within'} a relative change of {args.rtol:g}")
    return 0 if ok else 1


if __name__ == "__main__":
    sys.exit(main())
