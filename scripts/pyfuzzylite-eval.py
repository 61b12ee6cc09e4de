#!/usr/bin/env python3
"""Evaluates an FLL engine in pyfuzzylite on a grid of inputs.

Usage: pyfuzzylite-eval.py ENGINE.fll GRID.csv
GRID.csv: a header naming input variables, then one row of numbers per
evaluation. Prints a CSV: a header naming the output variables, then one row
per grid row (`nan` where an output has no value). Used by
crates/fuzzynav/tests/interop_pyfuzzylite.rs to check that the FLL files
fuzzynav writes load in fuzzylite and compute the same outputs.
"""
import csv
import math
import sys

import fuzzylite as fl


def main():
    # fuzzylite's C++ compares with an absolute tolerance of 1e-6
    # (fl::fuzzylite::macheps), which fuzzynav follows and which the
    # conformance datasets were made with; pyfuzzylite 8 defaults to 1e-3.
    fl.settings.atol = 1e-6
    engine_path, grid_path = sys.argv[1:3]
    engine = fl.FllImporter().from_file(engine_path)
    with open(grid_path, newline="") as f:
        rows = list(csv.reader(f))
    header, rows = rows[0], rows[1:]
    inputs = [engine.input_variable(name) for name in header]
    outputs = engine.output_variables
    w = csv.writer(sys.stdout, lineterminator="\n")
    w.writerow([o.name for o in outputs])
    for row in rows:
        for v, x in zip(inputs, row):
            v.value = float(x)
        engine.process()
        w.writerow(["nan" if math.isnan(o.value) else repr(float(o.value)) for o in outputs])


if __name__ == "__main__":
    main()
