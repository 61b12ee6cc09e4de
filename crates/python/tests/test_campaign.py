"""fuzzynav.campaign and its shards: the scenes and reports of `fuzzynav
campaign`, whole or split."""

import json
import subprocess

import pytest

import fuzzynav
from conftest import REPO


def dump(x):
    return json.dumps(x, sort_keys=True)


def without_wall(reports):
    return [{k: v for k, v in r.items() if k != "wall_s"} for r in reports]


def test_a_campaign_is_what_the_command_line_reports(fuzzynav_bin):
    py = fuzzynav.campaign(6, 40, "rooms,moving")
    out = subprocess.run(
        [fuzzynav_bin, "campaign", "--n", "6", "--seed", "40", "--class", "rooms,moving", "--json"],
        capture_output=True, text=True, check=True,
    )
    cli = json.loads(out.stdout)
    assert dump(without_wall(py["reports"])) == dump(without_wall(cli["reports"]))
    assert dump(without_wall(py["classes"])) == dump(without_wall(cli["classes"]))
    assert [s["seed"] for s in py["scenes"]] == list(range(40, 46)) * 2
    assert [s.get("class", "rooms") for s in py["scenes"]] == ["rooms"] * 6 + ["moving"] * 6


def test_shards_merged_in_any_order_give_the_whole_campaign():
    whole = fuzzynav.campaign(7, 3, "clutter", jobs=2)
    parts = fuzzynav.campaign_shard("clutter", 3, 4, 7) + fuzzynav.campaign_shard("clutter", 3, 0, 4, jobs=1)
    merged = fuzzynav.campaign_report(3, parts, 0.0)
    assert dump(merged["scenes"]) == dump(whole["scenes"])
    assert dump(without_wall(merged["reports"])) == dump(without_wall(whole["reports"]))
    assert fuzzynav.campaign_shard("clutter", 3, 2, 2) == []


def test_controller_texts_drive_as_the_folder_does():
    folder = REPO / "controllers"
    texts = fuzzynav.controller_texts(folder)
    assert set(texts) == {"source", "tracing", "avoidance", "weight"}
    a = fuzzynav.campaign(3, 9, "open", controllers=folder)
    b = fuzzynav.campaign(3, 9, "open", controllers=texts)
    assert dump(a["scenes"]) == dump(b["scenes"])


def test_campaign_errors():
    with pytest.raises(fuzzynav.FuzzynavError, match="unknown|class"):
        fuzzynav.campaign(2, 1, "mountains")
    with pytest.raises(fuzzynav.FuzzynavError, match="at least 1 scene"):
        fuzzynav.campaign(0)
    with pytest.raises(fuzzynav.FuzzynavError, match="before start"):
        fuzzynav.campaign_shard("rooms", 1, 5, 2)
    with pytest.raises(fuzzynav.FuzzynavError, match="scene result 0"):
        fuzzynav.campaign_report(1, [{"seed": "x"}], 0.0)
    assert "barn" in fuzzynav.class_names() and fuzzynav.class_names()[0] == "rooms"


def test_barn_shards_give_the_whole_bench(barn_dir):
    whole = fuzzynav.barn(barn_dir, sample=3, runs=2, scale=0.605)
    worlds = fuzzynav.barn_world_texts(barn_dir, 3)
    assert len(worlds) == 3
    parts = fuzzynav.barn_shard(worlds, 0, 4, runs=2, scale=0.605) + fuzzynav.barn_shard(
        worlds, 4, 6, runs=2, scale=0.605
    )
    assert dump(parts) == dump(whole["runs"])
    assert dump(fuzzynav.barn_summary(parts, scale=0.605)) == dump(whole["summary"])
    with pytest.raises(fuzzynav.FuzzynavError, match="map"):
        fuzzynav.barn(barn_dir, map="sideways")
