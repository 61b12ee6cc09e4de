"""``python -m fuzzynav.ray campaign|barn …``: a campaign or the BARN bench
on Ray, printed as JSON (``campaign``: ``{"classes", "reports"}`` as
``fuzzynav campaign --class … --json`` prints them; ``barn``: ``{"summary",
"wall_s", "runs"}`` as ``fuzzynav bench barn --json``)."""

import argparse
import json
import sys

import fuzzynav
import fuzzynav.ray as fray


def main(argv=None) -> int:
    p = argparse.ArgumentParser(prog="python -m fuzzynav.ray", description=__doc__)
    p.add_argument("--address", help="Ray cluster (ray://HOST:10001 or auto); default: local")
    p.add_argument("--shards", type=int, help="tasks per class (default: 4 per cluster CPU)")
    sub = p.add_subparsers(dest="what", required=True)
    c = sub.add_parser("campaign", help="random scenes, as `fuzzynav campaign`")
    c.add_argument("--n", type=int, default=100, help="scenes per class")
    c.add_argument("--seed", type=int, default=1, help="campaign seed: scene i is seed S + i")
    c.add_argument("--class", dest="classes", default="rooms", help="NAME[,NAME…] or all")
    c.add_argument("--profile", default="fuzzynav", help="thesis or fuzzynav")
    c.add_argument("--controller", help="folder with tracing.fcl, avoidance.fcl, weight.fcl")
    c.add_argument("--no-guard", action="store_true", help="the profile minus the footprint guard")
    c.add_argument("--scenes", action="store_true", help="also print every scene's result")
    b = sub.add_parser("barn", help="the BARN worlds, as `fuzzynav bench barn`")
    b.add_argument("dir", help="folder of world_NNN.json files")
    b.add_argument("--scale", type=float, default=1.0)
    b.add_argument("--map", choices=["known", "unknown"], default="known")
    b.add_argument("--runs", type=int, default=1)
    b.add_argument("--seed", type=int, default=1)
    b.add_argument("--sample", type=int)
    b.add_argument("--profile", default="fuzzynav")
    b.add_argument("--controller")
    a = p.parse_args(argv)
    try:
        if a.what == "campaign":
            r = fray.campaign(
                a.n, a.seed, a.classes, a.address, shards=a.shards, profile=a.profile,
                controllers=a.controller, guard=not a.no_guard,
            )
            out = {"classes": r["classes"], "reports": r["reports"]}
            if a.scenes:
                out["scenes"] = r["scenes"]
        else:
            out = fray.barn(
                a.dir, a.address, shards=a.shards, scale=a.scale, map=a.map, runs=a.runs,
                seed=a.seed, sample=a.sample, profile=a.profile, controllers=a.controller,
            )
    except fuzzynav.FuzzynavError as e:
        print(f"error: {e}", file=sys.stderr)
        return 2
    print(json.dumps(out, indent=2))
    return 0


if __name__ == "__main__":
    sys.exit(main())
