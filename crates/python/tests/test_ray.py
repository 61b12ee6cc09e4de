"""fuzzynav.ray: campaigns and the BARN bench split into Ray tasks give the
same per-scene results as one machine (and as the command line)."""

import json
import subprocess
import sys

import pytest

import fuzzynav
from conftest import REPO


def dump(x):
    return json.dumps(x, sort_keys=True)


def without_wall(reports):
    return [{k: v for k, v in r.items() if k != "wall_s"} for r in reports]


def test_split_cuts_contiguous_nearly_equal_ranges():
    import fuzzynav.ray as fr

    parts = fr.split(10, 3)
    assert [list(p) for p in parts] == [[0, 1, 2], [3, 4, 5], [6, 7, 8, 9]]
    assert [list(p) for p in fr.split(2, 5)] == [[0], [1]]
    with pytest.raises(fuzzynav.FuzzynavError):
        fr.split(3, 0)


def test_a_ray_campaign_equals_the_local_one_and_the_command_lines(local_ray, fuzzynav_bin):
    import fuzzynav.ray as fr

    on_ray = fr.campaign(9, 21, "rooms,corridors", shards=4)
    local = fuzzynav.campaign(9, 21, "rooms,corridors")
    assert dump(on_ray["scenes"]) == dump(local["scenes"])
    assert dump(without_wall(on_ray["reports"])) == dump(without_wall(local["reports"]))
    out = subprocess.run(
        [fuzzynav_bin, "campaign", "--n", "9", "--seed", "21", "--class", "rooms,corridors",
         "--json", "--jobs", "2"],
        capture_output=True, text=True, check=True,
    )
    cli = json.loads(out.stdout)
    assert dump(without_wall(on_ray["reports"])) == dump(without_wall(cli["reports"]))
    assert dump(without_wall(on_ray["classes"])) == dump(without_wall(cli["classes"]))


def test_controllers_and_profiles_travel_to_the_workers(local_ray):
    import fuzzynav.ray as fr

    a = fr.campaign(4, 5, "open", controllers=REPO / "controllers", profile="thesis", shards=2)
    b = fuzzynav.campaign(4, 5, "open", controllers=REPO / "controllers", profile="thesis")
    assert dump(a["scenes"]) == dump(b["scenes"])
    with pytest.raises(fuzzynav.FuzzynavError, match="unknown scene class"):
        fr.campaign(2, 1, "mountains")


def test_a_ray_barn_bench_equals_the_local_one_and_the_command_lines(local_ray, barn_dir, fuzzynav_bin):
    import fuzzynav.ray as fr

    on_ray = fr.barn(barn_dir, sample=4, runs=2, map="unknown", shards=3)
    local = fuzzynav.barn(barn_dir, sample=4, runs=2, map="unknown")
    assert dump(on_ray["runs"]) == dump(local["runs"])
    assert dump(on_ray["summary"]) == dump(local["summary"])
    out = subprocess.run(
        [fuzzynav_bin, "bench", "barn", str(barn_dir), "--sample", "4", "--runs", "2",
         "--map", "unknown", "--json"],
        capture_output=True, text=True, check=True,
    )
    cli = json.loads(out.stdout)
    assert dump(on_ray["summary"]) == dump(cli["summary"])
    assert dump(on_ray["runs"]) == dump(cli["runs"])


def test_the_module_runs_from_the_command_line(local_ray):
    # A fresh interpreter starts its own local Ray: keep it small.
    out = subprocess.run(
        [sys.executable, "-m", "fuzzynav.ray", "--shards", "2", "campaign", "--n", "3",
         "--seed", "8", "--class", "shapes"],
        capture_output=True, text=True, check=True, timeout=300,
    )
    printed = json.loads(out.stdout)
    local = fuzzynav.campaign(3, 8, "shapes")
    assert dump(without_wall(printed["reports"])) == dump(without_wall(local["reports"]))
    bad = subprocess.run(
        [sys.executable, "-m", "fuzzynav.ray", "campaign", "--class", "mountains"],
        capture_output=True, text=True, timeout=300,
    )
    assert bad.returncode == 2 and "unknown scene class `mountains`" in bad.stderr
