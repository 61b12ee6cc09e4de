"""fuzzynav against pyfuzzylite in the same interpreter, on the same .fll
files and the same inputs: the time of one ``process`` call, and the time
per row of a 10^4-row array (fuzzynav's ``evaluate``: one Rust loop;
pyfuzzylite: a Python loop of ``process``, its documented way, and — for
completeness — its NumPy-vectorised ``process`` on the whole array).

    python crates/python/bench/pyfuzzylite.py [--rows 10000] [FILE.fll …]

Default files: the project's tipper (crates/fuzzynav/tests/fixtures) and,
where the conformance data is, fuzzylite's ObstacleAvoidance and
SimpleDimmer examples. Prints a Markdown table (docs/benchmarks/python.md).
"""

import argparse
import os
import pathlib
import platform
import statistics
import sys
import time

import numpy as np

import fuzzylite as fl
import fuzzynav

REPO = pathlib.Path(__file__).resolve().parents[3]


def default_files():
    files = [REPO / "crates/fuzzynav/tests/fixtures/tipper.fll"]
    root = pathlib.Path(os.environ.get("FUZZYNAV_CONFORMANCE", REPO.parent / "shared/conformance"))
    for name in ("mamdani/ObstacleAvoidance.fll", "mamdani/SimpleDimmer.fll"):
        if (root / "fuzzylite" / name).exists():
            files.append(root / "fuzzylite" / name)
    return files


def best_of(fn, repeat):
    """Median of `repeat` timings of fn(), seconds."""
    times = []
    for _ in range(repeat):
        t = time.perf_counter()
        fn()
        times.append(time.perf_counter() - t)
    return statistics.median(times)


def measure(path, rows_n):
    ours = fuzzynav.Engine.load(path)
    theirs = fl.FllImporter().from_file(str(path))
    rng = np.random.default_rng(1)
    rows = np.column_stack(
        [rng.uniform(v["minimum"], v["maximum"], rows_n) for v in ours.inputs]
    )
    names = ours.input_names
    inputs = theirs.input_variables
    point = dict(zip(names, rows[0]))

    def fl_process():
        for v, x in zip(inputs, rows[0]):
            v.value = float(x)
        theirs.process()

    k = 200
    fl_one = best_of(lambda: [fl_process() for _ in range(k)], 5) / k
    k = 20000
    fz_one = best_of(lambda: [ours.process(point) for _ in range(k)], 5) / k

    def fl_loop():
        for row in rows:
            for v, x in zip(inputs, row):
                v.value = float(x)
            theirs.process()

    fl_row = best_of(fl_loop, 1) / rows_n

    def fl_vector():
        for v, col in zip(inputs, rows.T):
            v.value = col
        theirs.process()

    fl_vec = best_of(fl_vector, 3) / rows_n
    fz_row = best_of(lambda: ours.evaluate(rows), 7) / rows_n
    # Same answers (pyfuzzylite 8 and fuzzylite's C++ sample the centroid
    # a little differently: up to ~1e-6 of the range).
    fl_vector()
    ref = np.column_stack([np.asarray(o.value, dtype=float) for o in theirs.output_variables])
    got = ours.evaluate(rows)
    span = max(o["maximum"] - o["minimum"] for o in ours.outputs)
    worst = float(np.nanmax(np.abs(got - ref))) / span
    return {
        "name": path.stem,
        "inputs": len(names),
        "rules": len(ours.rules),
        "fl_one": fl_one, "fz_one": fz_one,
        "fl_row": fl_row, "fl_vec": fl_vec, "fz_row": fz_row,
        "worst": worst,
    }


def us(x):
    return f"{x * 1e6:.2f}"


def main():
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--rows", type=int, default=10_000)
    p.add_argument("files", nargs="*", type=pathlib.Path)
    a = p.parse_args()
    fl.settings.atol = 1e-6
    results = [measure(f, a.rows) for f in (a.files or default_files())]
    print(f"Python {platform.python_version()}, pyfuzzylite {fl.__version__}, "
          f"fuzzynav {fuzzynav.__version__}, numpy {np.__version__}, {a.rows} rows, "
          f"{platform.machine()} ({os.cpu_count()} CPUs)\n")
    print("| engine | inputs | rules | process: pyfuzzylite µs | process: fuzzynav µs | ratio "
          "| per row: pyfuzzylite loop µs | per row: fuzzynav evaluate µs | ratio "
          "| per row: pyfuzzylite vectorised µs | ratio | worst difference / range |")
    print("|---|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|")
    for r in results:
        print(f"| {r['name']} | {r['inputs']} | {r['rules']} | {us(r['fl_one'])} | {us(r['fz_one'])} "
              f"| {r['fl_one'] / r['fz_one']:.0f}× | {us(r['fl_row'])} | {us(r['fz_row'])} "
              f"| {r['fl_row'] / r['fz_row']:.0f}× | {us(r['fl_vec'])} | {r['fl_vec'] / r['fz_row']:.0f}× "
              f"| {r['worst']:.1e} |")
    return 0


if __name__ == "__main__":
    sys.exit(main())
