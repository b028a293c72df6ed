"""Fuzzing the parser and the solver with hypothesis (issue 5, item 3).

Random formulas go through the safe evaluator; random spec documents (valid ones on small meshes
and broken ones: wrong keys, types, values, mangled TOML; static remeshing of random, sometimes
broken OBJ meshes) go through ``load_spec`` and, when accepted, ``solve_spec``.  A case passes
when it either works or raises a ``TrussError`` (the one-line error a user sees); it fails on any
other exception, on a hang (a per-case time limit, SIGALRM; a spec that asked for a long run is
counted apart), on a stray Python warning or any output on file descriptor 2 (the user would see
it), or on a non-finite number in a report.

    /usr/bin/python3 benchmarks/fuzz.py [--cases 10000] [--timeout 3] [--seed 5]

prints the counts per outcome and the first inputs of every failure kind; exit code 1 when any
case failed.  tests/core/test_fuzz_sample.py runs a small derandomized sample of the same
strategies (benchmarks/fuzz_strategies.py).
"""

import argparse
import math
import os
import re
import signal
import sys
import tempfile
import time
import traceback
import warnings
from collections import Counter, defaultdict

import numpy as np
from hypothesis import HealthCheck, Phase, given, settings

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
if ROOT not in sys.path:
    sys.path.insert(0, ROOT)

HERE = os.path.dirname(os.path.abspath(__file__))
if HERE not in sys.path:
    sys.path.insert(0, HERE)

from TrussWorkbench.core.layouts import expressions  # noqa: E402
from TrussWorkbench.core.errors import TrussError  # noqa: E402
# the strategies, re-exported for tests/core/test_fuzz_sample.py
from fuzz_strategies import (EXPRESSION_TEXT, MESH_MARKER, SPEC_TEXT,  # noqa: E402,F401
                             broken_specs, mangled_text, mesh_specs, to_toml, valid_specs)

# --------------------------------------------------------------------------- checks

def check_expression(text):
    """Compile and evaluate one formula; returns the outcome name (raises on a real failure)."""
    try:
        function = expressions.compile_expression(text, name="fuzz")
    except TrussError:
        return "expression refused"
    t = np.linspace(-2.0, 2.0, 33)
    values = function(t)
    if values.shape != t.shape or values.dtype != np.float64:
        raise AssertionError(f"compiled formula gave shape {values.shape} {values.dtype}")
    try:
        checked = expressions.evaluate_checked(function, t, name="fuzz")
    except TrussError:
        return "expression not finite on [-2, 2]"
    if not np.isfinite(checked).all():
        raise AssertionError("evaluate_checked returned a non-finite value")
    return "expression ok"


# --------------------------------------------------------------------------- running a case

class CaseTimeout(BaseException):
    """Raised by SIGALRM inside a case that ran too long (BaseException: no except catches it)."""


def _alarm(signum, frame):
    raise CaseTimeout()


def check_spec(text, folder):
    """Load and, if valid, solve one spec text; returns the outcome name."""
    from TrussWorkbench.core.results.report import report_json
    from TrussWorkbench.core.pipeline import solve_spec
    from TrussWorkbench.spec import load_spec
    path = os.path.join(folder, "fuzz.toml")
    text, _, mesh = text.partition(MESH_MARKER)
    with open(path, "w", encoding="utf-8", errors="surrogatepass") as stream:
        stream.write(text)
    if mesh:
        with open(os.path.join(folder, "fuzz.obj"), "w", encoding="utf-8") as stream:
            stream.write(mesh)
    try:
        spec = load_spec(path)
    except TrussError:
        return "spec refused"
    try:
        solution = solve_spec(spec)
    except TrussError as error:
        if "non-finite" in str(error) and "report" in str(error):
            raise AssertionError(f"non-finite number caught by the report check: {error}")
        return "solve refused"
    if not np.isfinite(solution.V).all():
        raise AssertionError("non-finite vertex in a finished solve")
    report_json(solution.report)  # allow_nan=False and the finite check
    return "solved with warnings" if solution.report["warnings"] else "solved"


class StderrCapture:
    """Catch what a case writes to file descriptor 2 (Python and C++ alike: OpenMesh and
    OpenCASCADE print there), which a user would see on the terminal."""

    def __enter__(self):
        sys.stderr.flush()
        self.file = tempfile.TemporaryFile(mode="w+b")
        self.saved = os.dup(2)
        os.dup2(self.file.fileno(), 2)
        return self

    def __exit__(self, *exc):
        sys.stderr.flush()
        os.dup2(self.saved, 2)
        os.close(self.saved)
        self.file.seek(0)
        self.text = self.file.read().decode("utf-8", "replace")
        self.file.close()
        return False


def run_case(kind, payload, folder, timeout):
    """(outcome, detail) of one case; outcome names a failure kind when it failed."""
    capture = StderrCapture()
    with capture:
        outcome, detail = _run_case(kind, payload, folder, timeout)
    if capture.text.strip() and not outcome.startswith("FAIL"):
        return "FAIL stray output on stderr", capture.text.strip().splitlines()[0][:150]
    return outcome, detail


def _run_case(kind, payload, folder, timeout):
    previous = signal.signal(signal.SIGALRM, _alarm)
    signal.setitimer(signal.ITIMER_REAL, timeout)
    try:
        with warnings.catch_warnings(record=True) as caught:
            warnings.simplefilter("always")
            if kind == "expression":
                outcome = check_expression(payload)
            else:
                outcome = check_spec(payload, folder)
        signal.setitimer(signal.ITIMER_REAL, 0)
        if caught:
            w = caught[0]
            return "FAIL stray warning", f"{w.category.__name__}: {w.message} " \
                f"({os.path.relpath(w.filename, ROOT)}:{w.lineno})"
        return outcome, ""
    except CaseTimeout:
        signal.setitimer(signal.ITIMER_REAL, 0)
        if kind == "spec" and asked_for_a_long_run(payload, folder):
            return "long run asked for (timeout)", ""
        return "FAIL hang", f"no result within {timeout:g} s"
    except AssertionError as error:
        signal.setitimer(signal.ITIMER_REAL, 0)
        return "FAIL non-finite or wrong result", str(error)
    except Exception as error:  # the point: any exception but TrussError is a failure
        signal.setitimer(signal.ITIMER_REAL, 0)
        frames = traceback.extract_tb(error.__traceback__)
        where = next((f"{os.path.relpath(f.filename, ROOT)}:{f.lineno} {f.name}"
                      for f in reversed(frames) if ROOT in f.filename), "?")
        return "FAIL uncaught exception", f"{type(error).__name__}: {error} at {where}"
    finally:
        signal.setitimer(signal.ITIMER_REAL, 0)
        signal.signal(signal.SIGALRM, previous)


LONG_RUN_WORK = 2e5     # steps x sub-steps per step x vertices: a legitimately long solve


def asked_for_a_long_run(text, folder):
    """True when a spec that timed out asked for a long solve (many steps, sub-steps and
    vertices, e.g. a deleted ``steps`` key gives the default 800): not a hang."""
    from TrussWorkbench.spec import load_spec
    path = os.path.join(folder, "fuzz.toml")
    try:
        spec = load_spec(path)
    except Exception:
        return False
    n, m = spec.mesh.divisions
    vertices = (n + 1) * (2 * m + 1)
    substeps = max(1, math.ceil(spec.redistribution.omega * spec.flow.time_step))
    work = spec.flow.steps * substeps * vertices
    if spec.flow.method == "two-phase":
        # the fine flow runs up to core.solvers.two_phase.FINE_STEPS steps on refine^2 the vertices
        from TrussWorkbench.core.solvers.two_phase import FINE_STEPS
        work += FINE_STEPS * vertices * spec.flow.refine ** 2
    return work > LONG_RUN_WORK


class Tally:
    """Counts per outcome and the first few inputs of each failure."""

    def __init__(self, keep=3):
        self.counts, self.examples, self.keep = Counter(), defaultdict(list), keep
        self.details = Counter()

    def add(self, kind, payload, outcome, detail):
        self.counts[(kind, outcome)] += 1
        if outcome.startswith("FAIL"):
            key = (outcome, re.sub(r"\d+", "#", detail)[:160])   # one row per kind of failure
            self.details[key] += 1
            if len(self.examples[key]) < self.keep:
                self.examples[key].append(payload)

    @property
    def failures(self):
        return sum(n for (kind, outcome), n in self.counts.items() if outcome.startswith("FAIL"))

    def table(self):
        rows = [f"{'kind':<11} {'outcome':<34} {'cases':>7}"]
        for (kind, outcome), n in sorted(self.counts.items()):
            rows.append(f"{kind:<11} {outcome:<34} {n:>7}")
        rows.append(f"{'total':<46} {sum(self.counts.values()):>7}")
        return "\n".join(rows)

    def failure_report(self):
        rows = []
        for (outcome, detail), n in self.details.most_common():
            rows.append(f"{n:>6} x {outcome}: {detail}")
            for example in self.examples[(outcome, detail)][:1]:
                shown = example if len(example) < 1500 else example[:1500] + " ..."
                rows.append("         first input:\n" + "\n".join(
                    "           " + line for line in shown.splitlines()))
        return "\n".join(rows)


def fuzz(cases, timeout, seed=None, derandomize=False, tally=None):
    """Run ``cases`` expression cases and ``cases`` spec cases; returns the Tally."""
    tally = tally or Tally()
    folder = tempfile.mkdtemp(prefix="truss-fuzz-")
    options = dict(max_examples=cases, deadline=None, database=None, phases=[Phase.generate],
                   suppress_health_check=list(HealthCheck), derandomize=derandomize)

    @settings(**options)
    @given(EXPRESSION_TEXT)
    def expression_cases(text):
        tally.add("expression", text, *run_case("expression", text, folder, timeout))

    @settings(**options)
    @given(SPEC_TEXT)
    def spec_cases(text):
        tally.add("spec", text, *run_case("spec", text, folder, timeout))

    for function in (expression_cases, spec_cases):
        if seed is not None and not derandomize:
            function = __import__("hypothesis").seed(seed)(function)
        function()
    return tally


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--cases", type=int, default=10000,
                        help="total cases, half formulas and half spec documents")
    parser.add_argument("--timeout", type=float, default=3.0, help="seconds per case")
    parser.add_argument("--seed", type=int, default=5)
    args = parser.parse_args(argv)
    started = time.perf_counter()
    tally = fuzz(args.cases // 2, args.timeout, seed=args.seed)
    seconds = time.perf_counter() - started
    print(tally.table())
    print(f"{sum(tally.counts.values())} cases in {seconds:.1f} s "
          f"({1000 * seconds / max(sum(tally.counts.values()), 1):.1f} ms per case), "
          f"timeout {args.timeout:g} s per case, seed {args.seed}")
    if tally.failures:
        print(f"\n{tally.failures} failing cases:")
        print(tally.failure_report())
        return 1
    print("no failures: every case worked or gave a TrussError")
    return 0


if __name__ == "__main__":
    sys.exit(main())
