#!/usr/bin/env python3
"""Times one evaluation of each fuzzylite conformance engine in pyfuzzylite.

Same engines (.fll), same resolutions, same inputs (cycling through the rows
of each engine's .fld grid) as `cargo bench -p fuzzynav-fuzzy --bench
engines`. Prints `name  microseconds-per-evaluation`.

Usage:
    python3 -m venv /tmp/pyfl && /tmp/pyfl/bin/pip install pyfuzzylite
    /tmp/pyfl/bin/python scripts/bench-pyfuzzylite.py [FILTER] [--seconds S]
The folder comes from $FUZZYNAV_CONFORMANCE (default ../shared/conformance).
"""
import os
import sys
import time
from pathlib import Path

import fuzzylite as fl


def rows_of(fld: Path, n_in: int):
    lines = [l.split() for l in fld.read_text().splitlines() if l.strip() and not l.startswith("#")]
    return [[float(v) for v in r[:n_in]] for r in lines[1:]]


def main():
    args = sys.argv[1:]
    seconds = 1.0
    if "--seconds" in args:
        i = args.index("--seconds")
        seconds = float(args[i + 1])
        del args[i : i + 2]
    filt = args[0] if args else ""
    root = Path(os.environ.get("FUZZYNAV_CONFORMANCE", Path(__file__).resolve().parents[2] / "shared" / "conformance"))
    base = root / "fuzzylite"
    if not base.is_dir():
        sys.exit(f"conformance data missing: {base}")
    for path in sorted(base.rglob("*.fll")):
        name = str(path.relative_to(base).with_suffix(""))
        if filt not in name:
            continue
        engine = fl.FllImporter().from_file(str(path))
        inputs = engine.input_variables
        rows = rows_of(path.with_suffix(".fld"), len(inputs))
        # Warm up, then time whole passes over the grid until `seconds` elapse.
        n = 0
        start = time.perf_counter()
        deadline = start + seconds
        while True:
            for row in rows:
                for v, x in zip(inputs, row):
                    v.value = x
                engine.process()
                n += 1
                if n % 64 == 0 and time.perf_counter() > deadline:
                    break
            else:
                continue
            break
        elapsed = time.perf_counter() - start
        print(f"{name:45s} {elapsed / n * 1e6:10.2f}")
        sys.stdout.flush()


if __name__ == "__main__":
    main()
