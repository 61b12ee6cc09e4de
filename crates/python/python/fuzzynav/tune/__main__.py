"""``python -m fuzzynav.tune search|evaluate …``: search the pilot's
membership functions on Ray Tune and write a tuned controller folder, or
score a controller folder (default: the hand-designed one) on chosen
seeds and BARN worlds. Both print JSON."""

import argparse
import dataclasses
import json
import sys

import fuzzynav
from fuzzynav import tune as ft


def _settings(a) -> ft.Settings:
    return ft.Settings(
        classes=tuple(c for c in a.classes.split(",") if c),
        scenes=a.scenes,
        seed=a.seed,
        rungs=a.rungs,
        barn_dir=a.barn,
        barn_worlds=a.barn_worlds,
        barn_offset=a.barn_offset,
        barn_stride=a.barn_stride,
        barn_scale=a.barn_scale,
        barn_map=a.barn_map,
        penalty=a.penalty,
        barn_weight=a.barn_weight,
        trials=getattr(a, "trials", 1),
        search_seed=getattr(a, "search_seed", 1),
        concurrent=getattr(a, "concurrent", 2),
        base=a.base,
    )


def main(argv=None) -> int:
    p = argparse.ArgumentParser(prog="python -m fuzzynav.tune", description=__doc__)
    sub = p.add_subparsers(dest="what", required=True)
    for name in ("search", "evaluate"):
        q = sub.add_parser(name)
        d = ft.Settings()
        q.add_argument("--classes", default=",".join(d.classes))
        q.add_argument("--scenes", type=int, default=d.scenes, help="scenes per class per rung")
        q.add_argument("--seed", type=int, default=d.seed, help="first campaign seed")
        q.add_argument("--rungs", type=int, default=d.rungs)
        q.add_argument("--barn", help="folder of BARN world files (none: no BARN term)")
        q.add_argument("--barn-worlds", type=int, default=d.barn_worlds, help="worlds per rung")
        q.add_argument("--barn-offset", type=int, default=d.barn_offset)
        q.add_argument("--barn-stride", type=int, default=d.barn_stride)
        q.add_argument("--barn-scale", type=float, default=d.barn_scale)
        q.add_argument("--barn-map", default=d.barn_map, choices=["known", "unknown"])
        q.add_argument("--penalty", type=float, default=d.penalty)
        q.add_argument("--barn-weight", type=float, default=d.barn_weight)
        q.add_argument("--base", help="controller folder whose sets are scaled")
        if name == "search":
            q.add_argument("--trials", type=int, default=d.trials)
            q.add_argument("--search-seed", type=int, default=d.search_seed)
            q.add_argument("--concurrent", type=int, default=d.concurrent)
            q.add_argument("--address", help="Ray cluster (default: local)")
            q.add_argument("--out", required=True, help="controller folder to write")
        else:
            q.add_argument("--controller", help="folder to score (default: the hand-designed one)")
    a = p.parse_args(argv)
    try:
        s = _settings(a)
        if a.what == "search":
            r = ft.tune(s, address=a.address)
            files = ft.write(r, a.out)
            out = {
                "scales": r.scales, "metrics": r.metrics, "baseline": r.baseline,
                "trials": r.trials, "stopped_early": r.stopped_early, "wall_s": r.wall_s,
                "written": files, "settings": dataclasses.asdict(s),
            }
        else:
            out = ft.evaluate(a.controller or s.base_dir(), s)
    except fuzzynav.FuzzynavError as e:
        print(f"error: {e}", file=sys.stderr)
        return 2
    print(json.dumps(out, indent=2))
    return 0


if __name__ == "__main__":
    sys.exit(main())
