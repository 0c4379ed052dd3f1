"""The ``workbench`` command: run, validate and (optimisation) join studies.

User errors exit with code 2 and one message on stderr, without a traceback.
"""

from __future__ import annotations

import argparse
import sys
import warnings

from workbench.errors import WorkbenchError


def _parser() -> argparse.ArgumentParser:
    p = argparse.ArgumentParser(
        prog="workbench",
        description="Run, check or join a pantograph-damper study described in a YAML file.",
        epilog="examples:\n"
               "  workbench run studies/j6h36_characteristic.yaml   writes reports/j6h36_characteristic/\n"
               "  workbench validate studies/j6h36_sobol.yaml       checks the file, runs nothing\n"
               "  workbench worker studies/j6h36_redesign.yaml      adds a worker to a running search\n"
               "errors in a study file exit with code 2 and one message naming the file, key and value.",
        formatter_class=argparse.RawDescriptionHelpFormatter)
    sub = p.add_subparsers(dest="command", required=True)
    run = sub.add_parser("run", help="run a study file and write its report")
    run.add_argument("study", help="path to a study YAML file")
    run.add_argument("--out", default=None, help="report folder (default reports/<study name>)")
    run.add_argument("--executor", default=None,
                     help="override the study's executor: local, processes:N (N worker processes) or "
                          "dask://host:port (a running Dask scheduler)")
    val = sub.add_parser("validate", help="check a study file without running it")
    val.add_argument("study", help="path to a study YAML file")
    wk = sub.add_parser("worker", help="join a running optimisation study through its storage")
    wk.add_argument("study", help="path to the optimize study YAML file of the running search")
    wk.add_argument("--trials", type=int, default=None, help="trials this worker runs")
    return p


def _one_line_warning(message, category, filename, lineno, file=None, line=None) -> None:
    """Warnings as one plain line (no source line that looks like a crash)."""
    text = " ".join(str(message).split())
    print(f"workbench: warning: {text}", file=file or sys.stderr)


def main(argv: list[str] | None = None) -> int:
    args = _parser().parse_args(argv)
    warnings.showwarning = _one_line_warning
    from workbench import studies

    try:
        if args.command == "validate":
            studies.load_study(args.study)
            print(f"{args.study}: valid")
        elif args.command == "run":
            options = {"executor": args.executor} if args.executor else {}
            outcome = studies.execute_study(args.study, args.out, options)
            if outcome.headline:
                print(outcome.headline)
            print(f"report: {outcome.report_html}")
        elif args.command == "worker":
            module, config = studies.load_study(args.study)
            if not hasattr(module, "worker"):
                raise WorkbenchError(f"{args.study}: 'workbench worker' needs a study of kind 'optimize'")
            stats = module.worker(config, args.study, n_trials=args.trials)
            print(f"worker finished: {stats}" if stats else "worker finished")
    except WorkbenchError as exc:
        print(f"workbench: error: {exc}", file=sys.stderr)
        return 2
    except KeyboardInterrupt:
        print("workbench: interrupted; finished evaluations are kept in the cache", file=sys.stderr)
        return 130
    return 0


if __name__ == "__main__":  # pragma: no cover
    sys.exit(main())
