#!/usr/bin/env python3
"""ir-sim side of the simulator benchmark (docs/benchmarks/sim.md).

Steps a differential-drive robot with a 16-beam 2-D range sensor through
the same world as `cargo bench -p fuzzynav-sim --bench sim`: a 10 m x 10 m
walled room with 50 (or 100) obstacles -- circles of radius 0.15 m and
0.3 m squares alternating -- at the points of the R2 low-discrepancy
sequence, the robot starting at (5, 5) heading 0.3 rad. The robot wanders
with the same rule as the Rust bench (ahead unless something is within
about 0.85 m in front, then turn on the spot away from the nearer side).

One "control cycle" is 0.2 s of simulated time with one range scan, as in
the Rust bench. By default ir-sim takes one 0.2 s step per cycle (the most
favourable setting for it); --substeps 20 makes it take 20 steps of 10 ms
like fuzzynav-sim's physics (one scan per step, as ir-sim scans each step).

Headless, no plotting.  Usage:

    pip install ir-sim
    python3 scripts/bench-irsim.py [--obstacles 50] [--cycles 2000] [--substeps 1]
    python3 scripts/bench-irsim.py --compare   # also runs the Rust bench, prints ratios
"""

import argparse
import math
import os
import sys
import tempfile
import time

import numpy as np
import yaml

A1, A2 = 0.7548776662466927, 0.5698402909980533  # R2 sequence


def obstacles(n):
    """Same placement as `world()` in crates/sim/benches/sim.rs."""
    out, i, placed = [], 0, 0
    while placed < n:
        i += 1
        cx = 0.5 + 9.0 * math.modf(0.5 + A1 * i)[0]
        cy = 0.5 + 9.0 * math.modf(0.5 + A2 * i)[0]
        if math.hypot(cx - 5.0, cy - 5.0) < 0.8:
            continue
        if placed % 2 == 0:
            shape = {"name": "circle", "radius": 0.15}
        else:
            shape = {"name": "rectangle", "length": 0.3, "width": 0.3}
        out.append({"shape": shape, "state": [cx, cy, 0.0]})
        placed += 1
    return out


def world_yaml(n, step_time, beams):
    walls = [
        {"shape": {"name": "linestring", "vertices": [[0, 0], [10, 0], [10, 10], [0, 10], [0, 0]]},
         "state": [0, 0, 0]},
    ]
    return {
        "world": {"height": 10, "width": 10, "step_time": step_time, "sample_time": step_time,
                  "offset": [0, 0], "collision_mode": "stop"},
        "robot": [{
            "kinematics": {"name": "diff"},
            "shape": {"name": "rectangle", "length": 0.30, "width": 0.26},
            "state": [5.0, 5.0, 0.3],
            "vel_max": [0.28, 2.7],
            "sensors": [{"name": "lidar2d", "range_min": 0.0, "range_max": 2.0,
                         "angle_range": 2 * math.pi * (beams - 1) / beams, "number": beams}],
        }],
        "obstacle": [{"number": 1, **o} for o in obstacles(n)] + [{"number": 1, **w} for w in walls],
    }


def rust_cycles_per_second(root):
    """Run the criterion bench and read its mean time per cycle."""
    import json
    import subprocess

    subprocess.run(
        ["cargo", "bench", "-p", "fuzzynav-sim", "--bench", "sim", "--",
         "--warm-up-time", "1", "--measurement-time", "3"],
        cwd=root, check=True, stdout=subprocess.DEVNULL)
    out = {}
    for case in ("tag_3_pods_50_obstacles", "ring_16_sonars_50_obstacles",
                 "ring_16_sonars_100_obstacles"):
        path = os.path.join(root, "target", "criterion", "control_cycle", case, "new", "estimates.json")
        with open(path) as f:
            out[case] = 1e9 / json.load(f)["mean"]["point_estimate"]
    return out


def compare(cycles):
    root = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
    rust = rust_cycles_per_second(root)
    rows = [
        ("tag_3_pods_50_obstacles", 50),
        ("ring_16_sonars_50_obstacles", 50),
        ("ring_16_sonars_100_obstacles", 100),
    ]
    print(f"{'fuzzynav-sim case':32} {'cycles/s':>10} {'ir-sim cycles/s':>16} {'ratio':>8}")
    for case, n in rows:
        ir = run_irsim(n, cycles, 1, 16, quiet=True)
        print(f"{case:32} {rust[case]:10.0f} {ir:16.1f} {rust[case] / ir:8.0f}")
    return 0


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--obstacles", type=int, default=50)
    ap.add_argument("--cycles", type=int, default=2000)
    ap.add_argument("--substeps", type=int, default=1)
    ap.add_argument("--beams", type=int, default=16)
    ap.add_argument("--compare", action="store_true",
                    help="also run `cargo bench -p fuzzynav-sim --bench sim` and print ratios")
    args = ap.parse_args()
    if args.compare:
        return compare(args.cycles)
    run_irsim(args.obstacles, args.cycles, args.substeps, args.beams, quiet=False)
    return 0


def run_irsim(n_obstacles, cycles, substeps, beams, quiet):
    """Cycles per second of ir-sim in the benchmark world."""
    import contextlib
    import io

    os.environ.setdefault("MPLBACKEND", "Agg")  # headless: no GUI backend probing
    with contextlib.redirect_stdout(io.StringIO()):  # ir-sim's backend chatter
        import irsim  # imported late so --help works without it

    class args:  # the names the cycle below uses
        pass

    args.obstacles, args.cycles, args.substeps, args.beams = n_obstacles, cycles, substeps, beams

    step_time = 0.2 / args.substeps
    with tempfile.TemporaryDirectory() as d:
        path = os.path.join(d, "bench_world.yaml")
        with open(path, "w") as f:
            yaml.safe_dump(world_yaml(args.obstacles, step_time, args.beams), f)
        with contextlib.redirect_stdout(io.StringIO()):
            env = irsim.make(path, display=False, headless=True, log_level="ERROR")

    stats = {"collided": 0, "free": (5.0, 5.0, 0.3), "spin": None, "escape": 0}

    def cycle():
        scan = env.get_lidar_scan()
        r = np.asarray(scan["ranges"])
        a = scan["angle_min"] + scan["angle_increment"] * np.arange(len(r))
        a = (a + math.pi) % (2 * math.pi) - math.pi  # beam bearings, robot frame

        def beam(bearing):
            return r[int(np.argmin(np.abs((a - bearing + math.pi) % (2 * math.pi) - math.pi)))]

        # As the Rust rule: the nearest echo ahead (within 50 deg), left and
        # right (30-120 deg off); turn on the spot when it is within 0.85 m,
        # keeping the direction for at most 20 cycles, then push on for 5.
        front = r[np.abs(a) <= math.radians(50)].min()
        left = r[(a >= math.radians(30)) & (a <= math.radians(120))].min()
        right = r[(a <= -math.radians(30)) & (a >= -math.radians(120))].min()
        robot = env.robot
        if robot.collision:
            # ir-sim's 'stop' mode freezes a robot that collides; put it
            # back where it last was free, facing the other way, so the
            # benchmark keeps measuring a moving robot.
            stats["collided"] += 1
            x, y, th = stats["free"]
            robot.set_state([x, y, th + math.pi])
            robot.stop_flag = False
            robot.collision_flag = False
            action = [0.0, 0.0]
            stats["spin"], stats["escape"] = None, 0
        elif stats["escape"] > 0:
            stats["escape"] -= 1
            action = [0.2, 0.0]
        elif front < 0.85:
            ccw, cycles = stats["spin"] or (left > right, 0)
            if cycles >= 20:
                stats["spin"], stats["escape"] = None, 5
                action = [0.2, 0.0]
            else:
                stats["spin"] = (ccw, cycles + 1)
                action = [0.0, 2.1 if ccw else -2.1]
        else:
            stats["spin"] = None
            action = [0.2, 0.0]
        if not robot.collision:
            stats["free"] = tuple(float(v) for v in robot.state[:3, 0])
        for _ in range(args.substeps):
            env.step(np.array(action).reshape(2, 1))

    for _ in range(50):  # warm-up
        cycle()
    t0, c0 = time.perf_counter(), time.process_time()
    for _ in range(args.cycles):
        cycle()
    elapsed, cpu = time.perf_counter() - t0, time.process_time() - c0
    rate = args.cycles / elapsed
    if not quiet:
        print(f"ir-sim {irsim.__version__}: {args.obstacles} obstacles, {args.beams} beams, "
              f"{args.substeps} step(s) per 0.2 s cycle: {rate:.1f} cycles/s "
              f"({elapsed / args.cycles * 1e6:.0f} us per cycle); "
              f"{args.cycles / cpu:.1f} cycles per CPU-second")
        x, y, th = (float(v) for v in env.get_robot_state()[:3, 0])
        print(f"robot ended at ({x:.2f}, {y:.2f}, {th:.2f}); "
              f"collisions: {stats['collided']}")
    return rate


if __name__ == "__main__":
    sys.exit(main())
