"""fuzzynav.Engine: loading every format, process, evaluate, reading and
editing terms, saving, and errors with file:line:column."""

import threading
import time

import numpy as np
import pytest

import fuzzynav
from conftest import REPO

TIPPER_FLL = REPO / "crates/fuzzynav/tests/fixtures/tipper.fll"
TIPPER_FIS = REPO / "crates/fuzzynav/tests/fixtures/tipper.fis"
TRACING = REPO / "controllers/tracing.fcl"


def test_every_format_loads_and_the_fll_and_fis_tippers_agree():
    fll, fis = fuzzynav.Engine.load(TIPPER_FLL), fuzzynav.Engine.load(TIPPER_FIS)
    assert fll.input_names == fis.input_names
    assert fll.output_names == fis.output_names
    point = {n: 4.0 for n in fll.input_names}
    a, b = fll.process(point), fis.process(point)
    assert a.keys() == b.keys()
    for k in a:
        assert a[k] == pytest.approx(b[k], abs=1e-9)
    fcl = fuzzynav.Engine.load(TRACING)
    assert fcl.kind == "Mamdani"
    assert fcl.input_names == ["A", "D"]


def test_names_ranges_terms_and_rules_are_readable():
    e = fuzzynav.Engine.load(TRACING)
    a = e.inputs[0]
    assert (a["name"], a["minimum"], a["maximum"]) == ("A", -180.0, 180.0)
    names = [t["name"] for t in a["terms"]]
    assert names == ["NB", "NM", "NS", "ZZ", "PS", "PM", "PB"]
    zz = a["terms"][3]
    assert zz["kind"] == "Discrete"
    assert zz["parameters"] == [-15.0, 0.0, 0.0, 1.0, 15.0, 0.0]
    assert [o["name"] for o in e.outputs] == ["Vt", "St"]
    assert e.outputs[1]["defuzzifier"] == "Centroid"
    rules = e.rules
    assert len(rules) == 23 + 37
    assert rules[0]["block"] == "speed"
    assert rules[0]["text"].lower().startswith("if a is nb or a is nm then vt is ps")


def test_process_steers_back_to_the_path():
    e = fuzzynav.Engine.load(TRACING)
    left = e.process({"A": 0.0, "D": 30.0})
    right = e.process({"A": 0.0, "D": -30.0})
    on = e.process({"A": 0.0, "D": 0.0})
    assert left["St"] < -20 and right["St"] > 20
    assert abs(on["St"]) < 1e-9 and on["Vt"] == pytest.approx(30.0)


def test_evaluate_gives_what_a_loop_of_process_gives():
    e = fuzzynav.Engine.load(TRACING)
    rng = np.random.default_rng(7)
    rows = np.column_stack([rng.uniform(-180, 180, 500), rng.uniform(-40, 40, 500)])
    out = e.evaluate(rows)
    assert out.shape == (500, 2) and out.dtype == np.float64
    for i in range(0, 500, 37):
        one = e.process({"A": rows[i, 0], "D": rows[i, 1]})
        assert out[i, 0] == one["Vt"] and out[i, 1] == one["St"]
    # Any 2-D layout is read: a transposed (Fortran-ordered) view too.
    assert np.array_equal(e.evaluate(np.ascontiguousarray(rows.T).T), out)
    nan = e.evaluate(np.array([[np.nan, 0.0]]))
    assert np.isnan(nan).all()


def test_evaluate_releases_the_gil():
    e = fuzzynav.Engine.load(TRACING)
    rows = np.random.default_rng(1).uniform(-40, 40, (400_000, 2))
    span = {}

    def work():
        span["start"] = time.perf_counter()
        e.evaluate(rows)
        span["end"] = time.perf_counter()

    ticks = []
    t = threading.Thread(target=work)
    t.start()
    while t.is_alive():
        ticks.append(time.perf_counter())
    t.join()
    inside = [x for x in ticks if span["start"] < x < span["end"]]
    # Holding the GIL, the Rust loop would let this thread run only at the
    # interpreter's switch points around the call: a handful of ticks.
    assert span["end"] - span["start"] > 0.01
    assert len(inside) > 1000, (len(inside), span)


def test_set_term_moves_a_set_and_save_round_trips(tmp_path):
    e = fuzzynav.Engine.load(TRACING)
    before = e.process({"A": 0.0, "D": 10.0})["St"]
    zz = e.inputs[1]["terms"][3]
    e.set_term("D", "ZZ", [2 * x if i % 2 == 0 else x for i, x in enumerate(zz["parameters"])])
    after = e.process({"A": 0.0, "D": 10.0})["St"]
    assert after != before
    for ext in ("fll", "fcl", "fis"):
        path = tmp_path / f"moved.{ext}"
        e.save(path)
        back = fuzzynav.Engine.load(path)
        assert back.process({"A": 0.0, "D": 10.0})["St"] == pytest.approx(after, abs=1e-9)
    text = e.to_text("fll")
    assert fuzzynav.Engine.from_text(text, "fll").process({"A": 0.0, "D": 10.0})["St"] == pytest.approx(after, abs=1e-9)


def test_errors_carry_the_file_line_and_column(tmp_path):
    bad = tmp_path / "bad.fll"
    bad.write_text("Engine: bad\nInputVariable: a\n  range: 0 zz\n")
    with pytest.raises(fuzzynav.FuzzynavError, match=r"bad\.fll:3:\d+: .*zz"):
        fuzzynav.Engine.load(bad)
    assert issubclass(fuzzynav.FuzzynavError, ValueError)
    with pytest.raises(fuzzynav.FuzzynavError, match="cannot tell the engine format"):
        fuzzynav.Engine.load(tmp_path / "engine.txt")
    with pytest.raises(fuzzynav.FuzzynavError, match=r"text\.fcl:\d+:\d+"):
        fuzzynav.Engine.from_text("FUNCTION_BLOCK x\nVAR_INPUT\n a : REAL\n", "fcl", "text.fcl")
    e = fuzzynav.Engine.load(TRACING)
    with pytest.raises(fuzzynav.FuzzynavError, match="no value for input"):
        e.process({"A": 1.0})
    with pytest.raises(fuzzynav.FuzzynavError, match="no input called `Q`"):
        e.process({"A": 1.0, "D": 0.0, "Q": 1.0})
    with pytest.raises(fuzzynav.FuzzynavError, match="has 2 input"):
        e.evaluate(np.zeros((3, 3)))
    with pytest.raises(fuzzynav.FuzzynavError, match="no term called `XX`"):
        e.set_term("D", "XX", [0.0, 1.0])
    with pytest.raises(fuzzynav.FuzzynavError, match="term `ZZ`"):
        e.set_term("D", "ZZ", [5.0, 0.0, 1.0, 1.0, 0.0, 0.0])
    with pytest.raises(fuzzynav.FuzzynavError, match="unknown engine format"):
        e.to_text("xls")
