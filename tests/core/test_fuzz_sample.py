"""A small derandomized sample of benchmarks/fuzz.py (the 10 000-case run is the benchmark).

Random formulas through the safe evaluator and random spec documents (valid on small meshes,
broken, mangled TOML) through the parser and the solver: every case either works or raises a
TrussError; no other exception, no hang, no stray warning, no non-finite number in a report.
The harness itself is checked too: it must notice each kind of failure.
"""

import importlib.util
import os
import time
import tomllib

import pytest
from hypothesis import HealthCheck, Phase, given, settings

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
_spec = importlib.util.spec_from_file_location("truss_fuzz",
                                               os.path.join(ROOT, "benchmarks", "fuzz.py"))
fuzz = importlib.util.module_from_spec(_spec)
_spec.loader.exec_module(fuzz)

SAMPLE = dict(max_examples=60, deadline=None, database=None, derandomize=True,
              phases=[Phase.generate], suppress_health_check=list(HealthCheck))


def test_the_sample_has_no_failures():
    started = time.perf_counter()
    tally = fuzz.fuzz(cases=200, timeout=5.0, derandomize=True)
    seconds = time.perf_counter() - started
    print(tally.table())
    print(f"{sum(tally.counts.values())} cases in {seconds:.1f} s")
    assert tally.failures == 0, "\n" + tally.failure_report()
    outcomes = {outcome for _, outcome in tally.counts}
    # the sample reaches every stage: refused formulas, working formulas, refused specs, solves
    for needed in ("expression ok", "expression refused", "spec refused", "solved"):
        assert needed in outcomes, (needed, tally.table())


@settings(**SAMPLE)
@given(fuzz.valid_specs())
def test_the_toml_writer_round_trips(document):
    assert tomllib.loads(fuzz.to_toml(document)) == document


def test_the_toml_writer_handles_non_finite_and_nested_values():
    document = {"a": float("nan"), "b": [float("inf"), -float("inf")], "c": {"d": {"e": 1}},
                "f": [{"g": "x\"y"}, {"g": "\n"}], "h": [], "weird key": True}
    parsed = tomllib.loads(fuzz.to_toml(document))
    assert parsed["a"] != parsed["a"] and parsed["b"] == [float("inf"), -float("inf")]
    assert parsed["c"] == {"d": {"e": 1}} and parsed["f"] == [{"g": "x\"y"}, {"g": "\n"}]
    assert parsed["h"] == [] and parsed["weird key"] is True


def test_the_harness_reports_each_kind_of_failure(monkeypatch, tmp_path):
    folder = str(tmp_path)
    assert fuzz.run_case("expression", "0.05*(2*t-1)^2", folder, 5.0) == ("expression ok", "")
    assert fuzz.run_case("expression", "t.real", folder, 5.0)[0] == "expression refused"

    def crash(text):
        raise IndexError("boom")
    monkeypatch.setattr(fuzz, "check_expression", crash)
    outcome, detail = fuzz.run_case("expression", "t", folder, 5.0)
    assert outcome == "FAIL uncaught exception" and "IndexError: boom" in detail

    def hang(text):
        time.sleep(3.0)
    monkeypatch.setattr(fuzz, "check_expression", hang)
    started = time.perf_counter()
    assert fuzz.run_case("expression", "t", folder, 0.2)[0] == "FAIL hang"
    assert time.perf_counter() - started < 2.0

    def noisy(text):
        import warnings
        warnings.warn("overflow encountered", RuntimeWarning)
        return "expression ok"
    monkeypatch.setattr(fuzz, "check_expression", noisy)
    assert fuzz.run_case("expression", "t", folder, 5.0)[0] == "FAIL stray warning"

    def c_library_prints(text):   # what OpenMesh does: write straight to file descriptor 2
        os.write(2, b"PolyMeshT::add_face: complex edge\n")
        return "expression ok"
    monkeypatch.setattr(fuzz, "check_expression", c_library_prints)
    outcome, detail = fuzz.run_case("expression", "t", folder, 5.0)
    assert outcome == "FAIL stray output on stderr" and "complex edge" in detail


def test_a_report_with_nan_is_a_failure(monkeypatch, tmp_path):
    """check_spec must not let a NaN through: a finished solve with a NaN vertex fails."""
    import numpy as np
    from TrussWorkbench.core import pipeline

    real = pipeline.solve_spec

    def poisoned(spec, *args, **kwargs):
        solution = real(spec, *args, **kwargs)
        solution.result.V = solution.result.V.copy()
        solution.result.V[0, 0] = np.nan
        return solution
    monkeypatch.setattr(pipeline, "solve_spec", poisoned)
    text = fuzz.to_toml({
        "name": "square", "units": "m",
        "boundary": {"topology": "disk", "sides": [
            {"points": [[0, 0, 0], [0, 1, 0]]}, {"points": [[0, 1, 0], [1, 1, 0.2]]},
            {"points": [[1, 1, 0.2], [1, 0, 0]]}, {"points": [[1, 0, 0], [0, 0, 0]]}]},
        "mesh": {"divisions": [3, 3], "pattern": "grid"},
        "flow": {"steps": 2}})
    outcome, detail = fuzz.run_case("spec", text, str(tmp_path), 10.0)
    assert outcome == "FAIL non-finite or wrong result", (outcome, detail)


HOSTILE_FORMULAS = {"huge-exponent": "t^1e9", "deep": "(" * 300 + "t" + ")" * 300,
                    "too-long": "9" * 5000, "400-digits": "9" * 400,
                    "400-digits-times-t": "9" * 400 + "*t", "320-digit-exponent": "t^" + "9" * 320,
                    "import": "__import__('os')", "nul": "\x00", "10**400": "10**400",
                    "1e999": "1e999", "python-warning": "+100not t"}


@pytest.mark.parametrize("text", list(HOSTILE_FORMULAS.values()), ids=list(HOSTILE_FORMULAS))
def test_hostile_formulas_are_refused_quickly(text, tmp_path):
    outcome, detail = fuzz.run_case("expression", text, str(tmp_path), 5.0)
    assert outcome in ("expression refused", "expression not finite on [-2, 2]"), detail
