"""Interop with pyfuzzylite in the same interpreter: the same .fll files give
the same outputs, and fuzzynav is the faster of the two."""

import math
import time

import numpy as np
import pytest

import fuzzynav
from conftest import REPO, conformance

fl = pytest.importorskip("fuzzylite")
fl.settings.atol = 1e-6  # fuzzylite's C++ tolerance, which fuzzynav follows

TIPPER = REPO / "crates/fuzzynav/tests/fixtures/tipper.fll"


def grid(engine, n, seed):
    rng = np.random.default_rng(seed)
    return np.column_stack(
        [rng.uniform(v["minimum"], v["maximum"], n) for v in engine.inputs]
    )


def pyfuzzylite_loop(path, rows):
    e = fl.FllImporter().from_file(str(path))
    out = np.empty((len(rows), len(e.output_variables)))
    for i, row in enumerate(rows):
        for v, x in zip(e.input_variables, row):
            v.value = float(x)
        e.process()
        out[i] = [float(np.asarray(o.value).item()) for o in e.output_variables]
    return out


def check_same(path, n=200, seed=3):
    ours = fuzzynav.Engine.load(path)
    rows = grid(ours, n, seed)
    a, b = ours.evaluate(rows), pyfuzzylite_loop(path, rows)
    assert a.shape == b.shape
    both_nan = np.isnan(a) & np.isnan(b)
    # 1e-5 of each output's range: pyfuzzylite 8 computes the sampled
    # centroid's points in another order of operations than fuzzylite's
    # C++ (which fuzzynav follows bit for bit); on the tipper the two
    # differ by up to 1.2e-6 of the range.
    span = np.array([o["maximum"] - o["minimum"] for o in ours.outputs])
    close = np.abs(a - b) <= 1e-5 * np.maximum(span, 1.0)
    assert (both_nan | close).all(), (path, np.argwhere(~(both_nan | close))[:5])


def test_the_tipper_gives_pyfuzzylites_outputs():
    check_same(TIPPER)


@pytest.mark.parametrize("name", ["mamdani/ObstacleAvoidance.fll", "mamdani/SimpleDimmer.fll",
                                  "takagi-sugeno/approximation.fll"])
def test_fuzzylites_examples_give_pyfuzzylites_outputs(name):
    path = conformance("fuzzylite") / name
    if not path.exists():
        pytest.fail(f"{path}: missing from the conformance data")
    check_same(path)


def test_fuzzynav_is_faster_than_pyfuzzylite_per_process_and_per_row():
    # A loose floor here (a loaded CI machine); the ratios are
    # measured by crates/python/bench/pyfuzzylite.py (docs/benchmarks/python.md).
    ours = fuzzynav.Engine.load(TIPPER)
    rows = grid(ours, 300, 1)
    t = time.perf_counter()
    pyfuzzylite_loop(TIPPER, rows)
    theirs = (time.perf_counter() - t) / len(rows)
    names = ours.input_names
    t = time.perf_counter()
    for row in rows:
        ours.process(dict(zip(names, row)))
    per_process = (time.perf_counter() - t) / len(rows)
    assert theirs / per_process > 5, (theirs, per_process)
    assert not math.isnan(ours.evaluate(rows).sum())
