"""The ``workbench`` command: run, validate and (optimisation) join studies; open the design explorer.

User errors and errors of the environment (a folder that cannot be written, a full disk) exit
with code 2 and one message on stderr, without a traceback; a Dask scheduler lost during a run
exits with 1 (the cache keeps what was finished). Ctrl-C ends the run and its child processes
within seconds with 130; SIGTERM and SIGHUP the same way with 128 + the signal number.
"""

from __future__ import annotations

import argparse
import signal
import sys
import warnings
from types import FrameType
from typing import TextIO

from workbench.errors import WorkbenchError


def _parser() -> argparse.ArgumentParser:
    p = argparse.ArgumentParser(
        prog="workbench",
        description="Run, check or join a pantograph-damper study described in a YAML file.",
        epilog="examples:\n"
               "  workbench run studies/j6h36_characteristic.yaml   writes reports/j6h36_characteristic/\n"
               "  workbench validate studies/j6h36_sobol.yaml       checks the file, runs nothing\n"
               "  workbench design template > my_damper.yaml        a design file to fill in\n"
               "  workbench design show my_damper.yaml              the design resolved, in SI and as written\n"
               "  workbench worker studies/j6h36_redesign.yaml      adds a worker to a running search\n"
               "  workbench explore                                 the design explorer in the browser\n"
               "  workbench compile                                 compiles the numerical kernels up front\n"
               "errors in a study file exit with code 2 and one message naming the file, key and value.",
        formatter_class=argparse.RawDescriptionHelpFormatter)
    sub = p.add_subparsers(dest="command", required=True)
    run = sub.add_parser("run", help="run a study file and write its report")
    run.add_argument("study", help="path to a study YAML file")
    run.add_argument("--out", default=None, help="report folder (default reports/<study name>)")
    run.add_argument("--force", action="store_true",
                     help="replace the report folder even if it holds another kind of study's report or other files")
    run.add_argument("--accept-other-model", action="store_true",
                     help="resume a redesign search whose journal another model version made (recorded in its report)")
    run.add_argument("--executor", default=None,
                     help="override the study's executor: local, processes:N (N worker processes) or "
                          "dask://host:port (a running Dask scheduler)")
    val = sub.add_parser("validate", help="check any input file (study, design, installation, bench data) "
                                          "and list every problem; runs nothing")
    val.add_argument("file", help="a study, design, pantograph installation or bench-data file")
    des = sub.add_parser("design", help="design files: a template to fill in, or a file resolved and shown")
    des_sub = des.add_subparsers(dest="design_command", required=True)
    des_sub.add_parser("template", help="print a commented design file to fill in")
    show = des_sub.add_parser("show", help="print the resolved design in SI and as written, with sources")
    show.add_argument("file", help="a design file")
    ins = sub.add_parser("installation", help="pantograph installation files: a template to fill in")
    ins_sub = ins.add_subparsers(dest="installation_command", required=True)
    ins_sub.add_parser("template", help="print a commented installation file to fill in")
    wk = sub.add_parser("worker", help="join a running optimisation study through its storage")
    wk.add_argument("study", help="path to the optimize study YAML file of the running search")
    wk.add_argument("--trials", type=int, default=None, help="trials this worker runs")
    cp = sub.add_parser("compile", help="compile the numerical kernels into numba's cache now, in parallel "
                                        "(all, or those of the given studies), so that no run pays it")
    cp.add_argument("studies", nargs="*", help="study files: compile only the kernels of their kinds")
    cp.add_argument("--workers", type=int, default=None, help="processes (default: one per core)")
    ex = sub.add_parser("explore", help="open the design explorer: a local page that redraws the loop as you edit")
    ex.add_argument("design", nargs="?", default=None,
                    help="a design (parameter) file or a study file to start from (default J6H36-02-00)")
    ex.add_argument("--envelope", default=None, help="a target-envelope CSV (x_m, lower_N, upper_N[, envelope])")
    ex.add_argument("--port", type=int, default=5006, help="port of the page (default 5006)")
    ex.add_argument("--address", default="127.0.0.1",
                    help="address to listen on (default 127.0.0.1: this machine only)")
    ex.add_argument("--save-as", default=None, help="file name the save button offers (default <design>_explorer.yaml)")
    ex.add_argument("--no-browser", action="store_true", help="do not open a browser tab")
    return p


def _one_line_warning(message: Warning | str, category: type[Warning], filename: str, lineno: int,
                      file: TextIO | None = None, line: str | None = None) -> None:
    """Warnings as one plain line (no source line that looks like a crash)."""
    text = " ".join(str(message).split())
    print(f"workbench: warning: {text}", file=file or sys.stderr)


class Terminated(KeyboardInterrupt):
    """SIGTERM or SIGHUP: unwinds like Ctrl-C (staging folders removed, trial claims released)."""

    def __init__(self, signum: int):
        super().__init__(signum)
        self.signum = signum


def _terminate(signum: int, frame: FrameType | None) -> None:
    raise Terminated(signum)


def _os_error_line(exc: OSError) -> str:
    import errno

    where = f" {exc.filename}" if exc.filename else ""
    if exc.errno in (errno.ENOSPC, errno.EDQUOT):
        return f"the disk is full writing{where}; free some space (finished evaluations are kept) and run again"
    if exc.errno in (errno.EACCES, errno.EPERM, errno.EROFS):
        return f"cannot write{where} ({exc.strerror}); fix its permissions or choose another --out"
    return f"{exc.strerror or exc}{':' if where else ''}{where}"


def _validate(path: str) -> int:
    """Every problem of one input file, one line each; 2 if any is an error."""
    from workbench.studies.input_files import check_file

    kind, problems = check_file(path)
    errors = [p for p in problems if p.severity == "error"]
    warned = [p for p in problems if p.severity != "error"]
    if len(errors) == 1:
        print(f"workbench: error: {errors[0]}", file=sys.stderr)
    elif errors:
        print(f"workbench: error: {path}: {len(errors)} problems in this {kind} file:", file=sys.stderr)
        for p in errors:
            print(f"  {p}", file=sys.stderr)
    for p in warned:
        print(f"workbench: warning: {p}")
    if errors:
        return 2
    print(f"{path}: valid {kind} file" + (f" ({len(warned)} warning(s) above)" if warned else ""))
    return 0


def _design(args: argparse.Namespace) -> int:
    if args.design_command == "template":
        from workbench.damper.design_schema import template_text

        print(template_text())
        return 0
    import warnings as _warnings

    from workbench.damper.design import load_design
    from workbench.damper.design_show import design_text

    with _warnings.catch_warnings(record=True) as caught:
        _warnings.simplefilter("always")
        design = load_design(args.file)
    print(design_text(design))
    for w in caught:
        _one_line_warning(w.message, w.category, w.filename, w.lineno)
    return 0


def _compile(args: argparse.Namespace) -> int:
    """Compile the kernels (those of the studies' kinds, if given) into numba's cache; 1 if one failed."""
    from workbench import studies
    from workbench.damper.compilation import compile_kernels

    kinds = sorted({getattr(studies.load_study(s)[1], "kind", "") for s in args.studies}) or None
    if args.workers is not None and args.workers < 1:
        raise WorkbenchError(f"--workers: {args.workers}; give a number of processes >= 1")
    results = compile_kernels(kinds, workers=args.workers)
    failed = [(name, err) for name, _, err in results if err]
    for name, err in failed:
        print(f"workbench: error: kernel {name} did not compile: {err}", file=sys.stderr)
    print(f"compiled {len(results) - len(failed)} kernels" + (f", {len(failed)} failed" if failed else ""))
    return 1 if failed else 0


def main(argv: list[str] | None = None) -> int:
    args = _parser().parse_args(argv)
    warnings.showwarning = _one_line_warning
    for sig in (signal.SIGTERM, signal.SIGHUP):
        signal.signal(sig, _terminate)
    from workbench import studies

    try:
        if args.command == "validate":
            return _validate(args.file)
        elif args.command == "design":
            return _design(args)
        elif args.command == "installation":
            from workbench.pantograph.installation_schema import installation_template_text

            print(installation_template_text())
        elif args.command == "run":
            if args.out is not None and not args.out.strip():
                raise WorkbenchError("--out: an empty folder name; give the report folder, or leave --out out "
                                     "for reports/<study name>")
            options = {"executor": args.executor} if args.executor else {}
            if args.force:
                options["force"] = True
            if args.accept_other_model:
                options["accept_other_model"] = True
            outcome = studies.execute_study(args.study, args.out, options)
            if outcome.headline:
                print(outcome.headline)
            print(f"report: {outcome.report_html}")
        elif args.command == "compile":
            return _compile(args)
        elif args.command == "explore":
            from workbench.errors import require_extra

            require_extra("bokeh", "explorer", "the design explorer (workbench explore)")
            from workbench.explorer.server import serve

            return serve(args.design, args.envelope, address=args.address, port=args.port,
                         show=not args.no_browser, save_as=args.save_as)
        elif args.command == "worker":
            module, config = studies.load_study(args.study)
            if not hasattr(module, "worker"):
                raise WorkbenchError(f"{args.study}: 'workbench worker' needs a study of kind 'optimize'")
            stats = module.worker(config, args.study, n_trials=args.trials)
            print(f"worker finished: {stats}" if stats else "worker finished")
    except WorkbenchError as exc:
        print(f"workbench: error: {exc}", file=sys.stderr)
        return getattr(exc, "exit_code", 2)
    except KeyboardInterrupt as exc:
        signal.signal(signal.SIGINT, signal.SIG_IGN)  # a second Ctrl-C does not interrupt the tidying
        from workbench.processes import end_children

        end_children()
        signum = getattr(exc, "signum", signal.SIGINT)
        what = "interrupted" if signum == signal.SIGINT else f"stopped by {signal.Signals(signum).name}"
        print(f"workbench: {what}; finished evaluations are kept in the cache and a rerun resumes", file=sys.stderr)
        sys.stderr.flush()
        return 130 if signum == signal.SIGINT else 128 + signum
    except OSError as exc:
        print(f"workbench: error: {_os_error_line(exc)}", file=sys.stderr)
        return 2
    finally:
        signal.signal(signal.SIGINT, signal.default_int_handler)
    return 0


if __name__ == "__main__":  # pragma: no cover
    sys.exit(main())
