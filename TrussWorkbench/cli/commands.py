"""The headless commands (docs/spec.md).

    /usr/bin/python3 -m TrussWorkbench solve SPEC.toml --report REPORT.json   (core only)
    /usr/bin/python3 -m TrussWorkbench solve SPEC.toml --out DIR    (+ cut list, schedules, PNG)
    /usr/bin/python3 -m TrussWorkbench run SPEC.toml --out DIR                (FreeCAD document)
    /usr/bin/python3 -m TrussWorkbench demo [--out DIR]                       (Example 2, 10 m)

Exit codes: 0 done, 2 bad input (one line ``error: ...`` on stderr), 130 interrupted (Ctrl-C),
143 stopped by SIGTERM (the same clean stop as Ctrl-C: ``interrupt_handlers``), 141 quietly
when the reader of stdout or stderr went away (``demo | head -1``: what a shell reports for a
tool stopped by SIGPIPE), 1 an internal error (a short message; the traceback with --debug).
Progress goes to stderr as one line per 10 %; results and summaries go to stdout.
"""

import argparse
import contextlib
import os
import select
import signal
import sys
import threading
import time
import traceback
import warnings

from ..analysis import outputs as analysis_outputs
from ..analysis.spec_table import check_before_solve
from ..core.errors import Interrupted, SolveCancelled, TrussError, one_line
from ..core.results.report import report_json
from ..economy import step as economy_step
from ..headless import run as headless
from ..document.freecad_path import ensure_freecad
from ..output import (OutputSet, check_target, output_labels, probe_writable, recover,
                      spec_inputs, write_text_atomic)
from ..spec import load_spec

EXIT_OK, EXIT_INTERNAL, EXIT_INPUT, EXIT_INTERRUPTED = 0, 1, 2, 130
EXIT_BROKEN_PIPE = 128 + signal.SIGPIPE      # 141, as a shell reports a tool killed by SIGPIPE
PACKAGE = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))    # TrussWorkbench/
EXAMPLES = os.path.join(os.path.dirname(PACKAGE), "examples")
DEMO_SPEC = os.path.join(EXAMPLES, "demo.toml")


def main(argv=None):
    """Entry point; returns the exit code."""
    parser = _parser()
    args = parser.parse_args(argv)
    if args.command is None:
        parser.print_help(sys.stderr)
        return EXIT_INPUT
    try:
        # stderr holds progress and one error line: a numpy RuntimeWarning (an overflow in an
        # intermediate, checked for finiteness where it matters) is not printed
        with interrupt_handlers(), warnings.catch_warnings():
            warnings.simplefilter("ignore", RuntimeWarning)
            code = args.handler(args)
            sys.stdout.flush()       # a closed pipe shows here, not at the interpreter's exit
            return code
    except BrokenPipeError as error:
        # `demo | head -1`: the reader is gone.  Stop quietly like a tool killed by SIGPIPE
        # (the output set was committed whole or not at all); anything else is an OSError
        closed = _closed_standard_streams()
        if not closed:
            return _os_error(error)
        for stream in closed:        # the interpreter's last flush must not complain either
            os.dup2(os.open(os.devnull, os.O_WRONLY), stream.fileno())
        return EXIT_BROKEN_PIPE
    except TrussError as error:
        _error(one_line(error))
        return EXIT_INPUT
    except OSError as error:            # an output path that cannot be written
        return _os_error(error)
    except KeyboardInterrupt as error:      # Interrupted: SIGINT or SIGTERM
        signum = getattr(error, "signum", signal.SIGINT)
        _error(f"interrupted ({SIGNAL_NAMES.get(signum, f'signal {signum}')}); stopped")
        return 128 + signum
    except SolveCancelled:
        _error("interrupted (Ctrl-C); stopped")
        return EXIT_INTERRUPTED
    except Exception as error:  # an internal bug: short message, traceback on request
        if args.debug:
            traceback.print_exc()
        _error(f"internal error: {type(error).__name__}: {one_line(error)} "
               "(rerun with --debug for the traceback)")
        return EXIT_INTERNAL


SIGNAL_NAMES = {signal.SIGINT: "Ctrl-C", signal.SIGTERM: "SIGTERM"}


@contextlib.contextmanager
def interrupt_handlers():
    """SIGINT and SIGTERM raise Interrupted (a KeyboardInterrupt) for the command: both take
    Ctrl-C's path (a solver stops, ccx's process group is ended and its deck removed, the
    output set keeps the old files), and main exits 128 + signum.  Only the command line
    installs these, in the main thread; a signal that was ignored when the program started
    (SIG_IGN: nohup, a background job of a script) stays ignored."""
    previous = {}
    if threading.current_thread() is threading.main_thread():
        for signum in SIGNAL_NAMES:
            if signal.getsignal(signum) in (signal.SIG_DFL, signal.default_int_handler):
                previous[signum] = signal.signal(signum, _raise_interrupted)
    try:
        yield
    finally:
        for signum, handler in previous.items():
            signal.signal(signum, handler)


def _raise_interrupted(signum, _frame):
    raise Interrupted(signum)


def _os_error(error):
    where = f"{error.filename}: " if getattr(error, "filename", None) else ""
    _error(f"{where}{error.strerror or one_line(error)}; choose a writable path")
    return EXIT_INPUT


def _closed_standard_streams():
    """stdout and stderr where they are pipes whose reader has gone (poll reports POLLERR on
    the writing end of such a pipe)."""
    closed = []
    for stream in (sys.stdout, sys.stderr):
        try:
            descriptor = stream.fileno()
        except (AttributeError, OSError, ValueError):    # replaced by a test's capture
            continue
        poller = select.poll()
        poller.register(descriptor, select.POLLOUT)
        if any(events & select.POLLERR for _, events in poller.poll(0)):
            closed.append(stream)
    return closed


def _parser():
    parser = argparse.ArgumentParser(prog="python3 -m TrussWorkbench",
                                     description="Truss structures with equal members.")
    parser.set_defaults(command=None, debug=False)
    commands = parser.add_subparsers(dest="command")

    solve = commands.add_parser("solve", help="run the core on a spec and write the report")
    solve.add_argument("spec", help="spec file (TOML)")
    solve.add_argument("--report", help="where to write the report JSON (default: stdout)")
    solve.add_argument("--out", help="also write the cut list, node schedule and pictures "
                       "(no FreeCAD needed) into this folder")
    _common(solve)
    solve.set_defaults(handler=cmd_solve)

    run = commands.add_parser("run", help="build the FreeCAD document and write every output")
    run.add_argument("spec", help="spec file (TOML)")
    run.add_argument("--out", required=True, help="output folder (created if missing)")
    _common(run)
    run.set_defaults(handler=cmd_run)

    demo = commands.add_parser("demo", help="the paper's Example 2 at 10 m span, members 1 m")
    demo.add_argument("--out", default=os.path.join("out", "demo"), help="output folder")
    demo.add_argument("--spec", default=DEMO_SPEC, help=argparse.SUPPRESS)
    _common(demo)
    demo.set_defaults(handler=cmd_demo)
    return parser


def _common(parser):
    parser.add_argument("--quiet", action="store_true", help="no progress on stderr")
    parser.add_argument("--debug", action="store_true", help="show tracebacks of internal errors")


# --------------------------------------------------------------------------- commands


def check_outputs(args):
    """Refuse output paths that cannot be written before any work (a long solve must not end
    in an error about its report file): a folder, device, FIFO or link as --report, a file as
    --out (output_set.py has the rules)."""
    report = getattr(args, "report", None)
    if report:
        check_target(report, f"--report {report}")
    out = getattr(args, "out", None)
    if out and os.path.lexists(out) and not os.path.isdir(out):
        raise TrussError(f"--out {out} is a file, not a folder; give a folder name (it is "
                         "created if missing)")


def _prepared_outputs(args, spec, labels=None):
    """The OutputSet of --out (or None) and the --report path, checked against the inputs
    and for writability before the solve."""
    inputs = spec_inputs(spec)
    outputs = OutputSet(args.out, spec.name, inputs, labels) if getattr(args, "out", None) \
        else None
    report = getattr(args, "report", None)
    if outputs is not None:
        recover(args.out)            # a killed run's commit first: check whole sets only
        outputs.check()
    if report:
        check_target(report, f"--report {report}", inputs)
        if outputs is not None and any(os.path.abspath(report) == outputs.final(label)
                                       for label in outputs.names if label != "report"):
            raise TrussError(f"--report {report} is one of the files written into --out; "
                             "give another name")
        probe_writable(report, f"--report {report}")
    return outputs, report


def cmd_solve(args):
    check_outputs(args)
    spec = load_spec(args.spec)
    _check_analysis(spec)
    outputs, report = _prepared_outputs(args, spec, output_labels(freecad=False))
    with outputs if outputs is not None else contextlib.nullcontext():
        solution, _ = headless.run_spec(
            spec, outputs, report, progress=None if args.quiet else Progress(spec.name),
            check_progress=None if args.quiet else Progress(f"{spec.name} check"))
        _warn(solution.report)
        files = {}
        text = report_json(solution.report)
        if outputs is not None:
            if not report:
                with open(outputs.path("report"), "w", encoding="utf-8") as stream:
                    stream.write(text)
            files = outputs.commit()
    if report:
        write_text_atomic(report, text, f"--report {report}")
        files["report"] = os.path.abspath(report)
    if files:
        print(summary(solution.report))
        for label, path in files.items():
            print(f"{label}: {path}")
    else:
        print(text)
    return EXIT_OK


def _check_analysis(spec):
    """[analysis] node numbers and loads against the patch, before the solve."""
    if spec.analysis is not None:
        check_before_solve(spec)


def cmd_run(args):
    check_outputs(args)
    spec = load_spec(args.spec)
    _check_analysis(spec)
    _prepared_outputs(args, spec)
    _require_freecad()
    from ..document import run as run_document  # FreeCAD: importable only after _require_freecad
    files, report = run_document.run_spec(spec, args.out,
                                          progress=None if args.quiet else Progress(spec.name))
    _warn(report)
    print(summary(report))
    for label, path in files.items():
        print(f"{label}: {path}")
    return EXIT_OK


def cmd_demo(args):
    check_outputs(args)
    spec = load_spec(args.spec)
    with_freecad = _make_api_available()
    outputs, _ = _prepared_outputs(args, spec, None if with_freecad else ("report",))
    progress = None if args.quiet else Progress(spec.name)
    if with_freecad:
        from ..document import run as run_document  # FreeCAD: after _make_api_available
        files, report = run_document.run_spec(spec, args.out, progress=progress)
        print(f"demo: {spec.name} ({_span_text(spec)}), outputs in {os.path.abspath(args.out)}")
        for label, path in files.items():
            print(f"  {label}: {path}")
    else:
        with outputs:
            solution, _ = headless.run_spec(spec, progress=progress)
            report = solution.report
            with open(outputs.path("report"), "w", encoding="utf-8") as stream:
                stream.write(report_json(report))
            path = outputs.commit()["report"]
        print("demo: the FreeCAD document builder (TrussWorkbench/document/make.py) is not "
              "available; ran the core only")
        print(f"  report: {os.path.abspath(path)}")
    print(summary(report))
    print(lengths_table(report))
    return EXIT_OK


def _make_api_available():
    """The document builder (document/make.py) and FreeCAD; without them demo runs the core."""
    if not os.path.isfile(os.path.join(PACKAGE, "document", "make.py")):
        return False
    try:
        _require_freecad()
    except TrussError:
        return False
    return True


def _require_freecad():
    try:
        ensure_freecad()
    except ImportError as error:
        raise TrussError(f"`run` builds a FreeCAD document and needs FreeCAD: {error}; "
                         "`solve` runs the core alone") from None


def _span_text(spec):
    return f"units {spec.units}, target {spec.redistribution.length} {spec.units}" \
        if spec.redistribution.length else f"units {spec.units}"


# --------------------------------------------------------------------------- output


class Progress:
    """progress(fraction, message) -> one stderr line per 10 % (and the last one)."""

    def __init__(self, name, stream=None, every=0.1):
        self.name, self.stream, self.every = name, stream or sys.stderr, every
        self.next = every
        self.started = time.perf_counter()

    def __call__(self, fraction, message):
        if fraction + 1e-12 < self.next:
            return
        while self.next <= fraction + 1e-12:
            self.next += self.every
        elapsed = time.perf_counter() - self.started
        print(f"{self.name}: {100 * min(fraction, 1.0):3.0f} %  {message}  [{elapsed:.1f} s]",
              file=self.stream, flush=True)


def summary(report):
    """A few lines: members, groups, share of equal members, the largest group's spread."""
    members = report["members"]
    groups = members["groups"]
    units = report["units"]
    largest = max(groups, key=lambda g: g["count"]) if groups else None
    lines = [f"{report.get('name', 'truss')}: {report['mesh']['vertices']} nodes, "
             f"{members['count']} members in {members['distinct_lengths']} length groups "
             f"(tolerance {members.get('group_tolerance', 0):g} {units})"]
    if largest:
        lines.append(f"  equal members: {largest['count']} of {members['count']} "
                     f"({100 * members['equal_fraction']:.2f} %), node-to-node length "
                     f"{largest['length']:.6g} {units}, spread "
                     f"{largest['max'] - largest['min']:.3g} {units} "
                     f"({largest['min']:.6g}..{largest['max']:.6g})")
    solver = report["solver"]
    lines.append(f"  solver: {solver['steps']} steps in {solver['seconds']:.2f} s "
                 f"({1000 * solver['seconds_per_step']:.1f} ms/step); surface area "
                 f"{report['surface']['area']:.6g} {units}^2")
    if "economy" in report:
        lines.append(economy_step.summary_line(report))
    if "analysis" in report:
        lines.append(analysis_outputs.summary_line(report["analysis"], units))
    lines += [f"  warning: {w}" for w in report["warnings"]]
    return "\n".join(lines)


def lengths_table(report):
    """The families' member lengths (target, min, max, mean) like the paper's Table 4."""
    units = report["units"]
    rows = [f"{'family':<14} {'members':>7} {'target':>10} {'min':>10} {'max':>10} "
            f"{'mean':>10} {'max dev':>8}   ({units})"]
    for f in report["families"]:
        target = "-" if f["target"] is None else f"{f['target']:.6g}"
        rows.append(f"{f['name']:<14} {f['members']:>7} {target:>10} {f['min']:>10.6g} "
                    f"{f['max']:>10.6g} {f['mean']:>10.6g} {100 * f['max_rel_dev']:>7.3f}%")
    return "\n".join(rows)


def _write_text(path, text):
    write_text_atomic(path, text)


def _warn(report):
    """Each warning of a finished run on stderr too (the report on stdout may be JSON)."""
    for warning in report.get("warnings") or []:
        print(f"warning: {warning}", file=sys.stderr, flush=True)


def _error(message):
    print(f"error: {message}", file=sys.stderr, flush=True)
