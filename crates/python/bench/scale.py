"""What a campaign costs, locally and on a local Ray, for docs/scale.md:
wall time, CPU-seconds per scene (all the process's threads, or all the Ray
workers'), and the per-scene results checked equal.

    python crates/python/bench/scale.py [--n 100] [--classes all] [--cpus 2]
"""

import argparse
import json
import os
import resource
import sys
import time

import fuzzynav


def cpu_self():
    r = resource.getrusage(resource.RUSAGE_SELF)
    return r.ru_utime + r.ru_stime


def cpu_children():
    r = resource.getrusage(resource.RUSAGE_CHILDREN)
    return r.ru_utime + r.ru_stime


def main():
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--n", type=int, default=100, help="scenes per class")
    p.add_argument("--seed", type=int, default=1)
    p.add_argument("--classes", default="all")
    p.add_argument("--cpus", type=int, default=2)
    a = p.parse_args()
    names = fuzzynav.class_names() if a.classes == "all" else a.classes.split(",")
    rows = []
    # One process, one thread per class run: CPU-seconds per scene by class.
    for c in names:
        t, u = time.perf_counter(), cpu_self()
        r = fuzzynav.campaign(a.n, a.seed, c, jobs=1)
        rows.append((c, time.perf_counter() - t, cpu_self() - u, r["reports"][0]["success_rate"]))
    t, u = time.perf_counter(), cpu_self()
    local = fuzzynav.campaign(a.n, a.seed, names, jobs=a.cpus)
    local_wall, local_cpu = time.perf_counter() - t, cpu_self() - u

    import ray
    import fuzzynav.ray as fr

    t = time.perf_counter()
    ray.init(num_cpus=a.cpus, include_dashboard=False, log_to_driver=False)
    start_s = time.perf_counter() - t
    fr.campaign(2, 1, "rooms", shards=a.cpus)  # warm the workers
    t = time.perf_counter()
    on_ray = fr.campaign(a.n, a.seed, names)
    ray_wall = time.perf_counter() - t
    same = json.dumps(on_ray["scenes"], sort_keys=True) == json.dumps(local["scenes"], sort_keys=True)
    ray.shutdown()

    total = a.n * len(names)
    print(f"{a.n} scenes per class, seed {a.seed}, {os.cpu_count()} CPUs, load "
          f"{os.getloadavg()[0]:.1f} at the end\n")
    print("| class | CPU s / scene | success |")
    print("|---|---:|---:|")
    for c, wall, cpu, ok in rows:
        print(f"| {c} | {cpu / a.n:.4f} | {ok:.2f} |")
    mean_cpu = sum(r[2] for r in rows) / total
    print(f"| **mean** | **{mean_cpu:.4f}** | |\n")
    print(f"| run | scenes | wall s | scenes/s |")
    print("|---|---:|---:|---:|")
    print(f"| fuzzynav.campaign, {a.cpus} threads | {total} | {local_wall:.2f} | {total / local_wall:.0f} |")
    print(f"| fuzzynav.ray.campaign, local Ray of {a.cpus} CPUs | {total} | {ray_wall:.2f} | {total / ray_wall:.0f} |")
    print(f"\nray.init: {start_s:.1f} s; Ray per-scene results equal to the local run's: {same}")
    print(f"10^6 scenes at {mean_cpu:.4f} CPU s each: {1e6 * mean_cpu / 3600:.1f} core-hours")
    return 0 if same else 1


if __name__ == "__main__":
    sys.exit(main())
