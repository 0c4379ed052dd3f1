"""Compile time of the numerical kernels, run with ``python benchmarks/bench_compile.py [study ...]``.

For each shipped study (``studies/*.yaml``, or the files given), with an empty kernel cache (a fresh
``NUMBA_CACHE_DIR``, fresh subprocesses): the wall seconds of the first run (compiling the kernels
it uses) and of the second (loading them from the cache), and the kernels compiled in each with
numba's own timings (the ``numba:compile`` events of :mod:`numba.core.event`: start to end of each
kernel's compilation, its callees included, in CPU seconds of the compiling thread, which the
machine's load changes little). A kernel compiled again in the second run cannot be
cached (a closure, a function taking a function): the table names it. The report folders go to a
temporary folder. The machine is shared: the load average is printed with the table.

Writes ``benchmarks/results/compile.md`` (the README embeds it; ``python tools/readme_blocks.py``)
and the per-kernel seconds to ``workbench/compile_times.csv`` (the estimate the compile notice
gives). ``--child`` is the subprocess's mode (one study run, the events to a JSON file).
"""

from __future__ import annotations

import argparse
import csv
import json
import os
import resource
import subprocess
import sys
import tempfile
import time
from pathlib import Path

import yaml

ROOT = Path(__file__).resolve().parents[1]
RESULTS = ROOT / "benchmarks" / "results" / "compile.md"
TIMES = ROOT / "workbench" / "compile_times.csv"


def _child(study: str, out_json: str, report: str) -> int:
    """One study run in this process; every numba:compile event of a workbench kernel to ``out_json``."""
    from numba.core import event

    records: list[dict] = []
    stack: list[float] = []

    class Recorder(event.Listener):
        def on_start(self, ev) -> None:
            stack.append((time.perf_counter(), time.thread_time()))

        def on_end(self, ev) -> None:
            start, cpu = stack.pop()
            disp = (ev.data or {}).get("dispatcher")
            fn = getattr(disp, "py_func", None)
            module = getattr(fn, "__module__", "") or ""
            if module.startswith("workbench."):
                records.append({"kernel": f"{module}.{fn.__qualname__}", "wall_s": time.perf_counter() - start,
                                "seconds": time.thread_time() - cpu,  # CPU: what the machine's load does not change
                                "depth": len(stack), "args": str((ev.data or {}).get("args"))})

    event.register("numba:compile", Recorder())
    from workbench.cli import main
    from workbench.damper import compilation

    ahead: list[dict] = []  # kernels compiled before the run in parallel processes (compilation.prepare)
    compile_kernels = compilation.compile_kernels

    def recording(*args, **kwargs):
        results = compile_kernels(*args, **kwargs)
        ahead.extend({"kernel": name, "seconds": sec, "error": err} for name, sec, err in results)
        return results

    compilation.compile_kernels = recording

    t0 = time.perf_counter()
    rc = main(["run", study, "--out", report, "--force"])
    Path(out_json).write_text(json.dumps({"rc": rc, "run_s": time.perf_counter() - t0, "events": records,
                                          "ahead": ahead}))
    return rc


def _run(study: Path, cache: str, work: str, tag: str) -> dict:
    out_json = os.path.join(work, f"{study.stem}_{tag}.json")
    env = dict(os.environ, NUMBA_CACHE_DIR=cache, PYTHONPATH=str(ROOT))
    t0 = time.perf_counter()
    cpu0 = resource.getrusage(resource.RUSAGE_CHILDREN)
    proc = subprocess.run([sys.executable, __file__, "--child", str(study), out_json,
                           os.path.join(work, f"report_{study.stem}")],
                          env=env, capture_output=True, text=True)
    wall = time.perf_counter() - t0
    cpu1 = resource.getrusage(resource.RUSAGE_CHILDREN)
    if proc.returncode != 0 or not os.path.exists(out_json):
        raise SystemExit(f"{study}: the run failed (exit {proc.returncode}):\n{proc.stderr[-2000:]}")
    data = json.loads(Path(out_json).read_text())
    data["wall_s"] = wall
    data["cpu_s"] = (cpu1.ru_utime - cpu0.ru_utime) + (cpu1.ru_stime - cpu0.ru_stime)  # its processes' too
    return data


def _top(events: list[dict]) -> list[dict]:
    """The kernels compiled at the top (called from Python), with their callees' time."""
    return [e for e in events if e["depth"] == 0]


def measure(studies: list[Path]) -> list[dict]:
    rows = []
    for study in studies:
        with tempfile.TemporaryDirectory(prefix="bench_compile_") as work:
            cache = os.path.join(work, "numba_cache")
            os.makedirs(cache)
            first = _run(study, cache, work, "first")
            second = _run(study, cache, work, "second")
        kind = yaml.safe_load(study.read_text(encoding="utf-8")).get("kind", "")
        rows.append({"study": study, "kind": kind, "first": first, "second": second})
        print(f"{study.name}: first {first['wall_s']:.1f} s, second {second['wall_s']:.1f} s, "
              f"{len(_top(first['events']))} kernels compiled, {len(second['events'])} compiled again",
              file=sys.stderr, flush=True)
    return rows


def _name(kernel: str) -> str:
    return kernel.removeprefix("workbench.")


def table(rows: list[dict], argv: list[str], load: tuple[float, float]) -> str:
    cmd = " ".join(["python benchmarks/bench_compile.py", *argv])
    lines = [f"Measured by `{cmd}` on this machine (2 cores, shared: load average {load[0]:.1f} before, "
             f"{load[1]:.1f} after), each study in fresh processes with an empty kernel cache "
             "(a fresh `NUMBA_CACHE_DIR`).", "",
             "| study | first run [s] | second run [s] | first - second [s] | CPU first / second [s] | "
             "kernels compiled | compiled again |",
             "|---|---:|---:|---:|---:|---:|---|"]
    for r in rows:
        f, s = r["first"], r["second"]
        again = ", ".join(sorted({_name(e["kernel"]) for e in _top(s["events"])})) or "none"
        lines.append(f"| `{r['study'].name}` | {f['wall_s']:.1f} | {s['wall_s']:.1f} | "
                     f"{f['wall_s'] - s['wall_s']:.1f} | {f['cpu_s']:.0f} / {s['cpu_s']:.0f} | "
                     f"{len(_top(f['events'])) + len(f.get('ahead', []))} | {again} |")
    lines += ["", "Compile time per kernel (CPU seconds of the first run; a kernel's callees are compiled within it; "
              "a kernel compiled ahead in a worker process, its CPU seconds there):", "",
              "| kernel | compile CPU [s] | studies |", "|---|---:|---|"]
    by_kernel: dict[str, tuple[float, set[str]]] = {}
    for r in rows:
        for e in _top(r["first"]["events"]) + r["first"].get("ahead", []):
            sec, names = by_kernel.get(e["kernel"], (0.0, set()))
            by_kernel[e["kernel"]] = (max(sec, e["seconds"]), names | {r["study"].stem})
    for kernel, (sec, names) in sorted(by_kernel.items(), key=lambda kv: -kv[1][0]):
        lines.append(f"| `{_name(kernel)}` | {sec:.1f} | {', '.join(sorted(names))} |")
    return "\n".join(lines) + "\n"


def per_kernel(rows: list[dict]) -> dict[tuple[str, str], tuple[float, set[str]]]:
    """(kernel, signature) -> (largest first-run compile seconds over the studies, the studies' kinds)."""
    out: dict[tuple[str, str], tuple[float, set[str]]] = {}
    for r in rows:
        for e in _top(r["first"]["events"]):
            key = (e["kernel"], e["args"])
            sec, kinds = out.get(key, (0.0, set()))
            out[key] = (max(sec, e["seconds"]), kinds | {r["kind"]})
    return out


def write_times(rows: list[dict]) -> None:
    """Merge the measured kernels into ``workbench/compile_times.csv`` (kernel, signature, seconds, kinds):
    the notice's estimate and what ``workbench compile`` compiles."""
    known: dict[tuple[str, str], tuple[float, set[str]]] = {}
    if TIMES.exists():
        with TIMES.open(newline="") as fh:
            known = {(r["kernel"], r["signature"]): (float(r["seconds"]), set(filter(None, r["kinds"].split(";"))))
                     for r in csv.DictReader(fh)}
    from workbench.damper.compilation import Kernel

    for r in rows:  # compiled ahead in worker processes: their CPU seconds, the signature already known
        for e in r["first"].get("ahead", []):
            for key in [key for key in known if key[0] == e["kernel"] and not e["error"]]:
                known[key] = (round(e["seconds"], 1), known[key][1] | {r["kind"]})
    for key, (sec, kinds) in per_kernel(rows).items():
        try:
            Kernel(key[0], key[1], sec, ()).argument_types()
        except Exception:  # a type numba's repr does not rebuild: compiled by the run only
            print(f"{key[0]}: signature {key[1]} not kept (not parsed back)", file=sys.stderr)
            continue
        known[key] = (round(sec, 1), kinds | known.get(key, (0.0, set()))[1])
    with TIMES.open("w", newline="") as fh:
        w = csv.writer(fh, lineterminator="\n")
        w.writerow(["kernel", "signature", "seconds", "kinds"])
        for (k, sig), (sec, kinds) in sorted(known.items()):
            w.writerow([k, sig, sec, ";".join(sorted(kinds))])


def main(argv: list[str] | None = None) -> int:
    argv = sys.argv[1:] if argv is None else argv
    if argv[:1] == ["--child"]:
        return _child(*argv[1:4])
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("studies", nargs="*", help="study files (default: every studies/*.yaml)")
    p.add_argument("--out", default=str(RESULTS), help="the Markdown table (default benchmarks/results/compile.md)")
    p.add_argument("--no-times", action="store_true", help="do not update workbench/compile_times.csv")
    args = p.parse_args(argv)
    studies = [Path(s) for s in args.studies] or sorted((ROOT / "studies").glob("*.yaml"))
    before = os.getloadavg()[0]
    rows: list[dict] = []
    for study in studies:  # the table and the times written after each study: an interrupted run keeps them
        rows += measure([study])
        text = table(rows, argv, (before, os.getloadavg()[0]))
        Path(args.out).write_text(text, encoding="utf-8")
        if not args.no_times:
            write_times(rows[-1:])
    print(text)
    return 0


if __name__ == "__main__":
    sys.exit(main())
