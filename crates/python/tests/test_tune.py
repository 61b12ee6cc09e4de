"""fuzzynav.tune: the scaling of the sets, the objective, and a tiny real
search on Ray Tune (Optuna TPE, ASHA) that writes a controller folder."""

import json

import pytest

import fuzzynav
from fuzzynav import tune as ft
from conftest import REPO, optional_conformance

BASE = str(REPO / "controllers")


def test_the_parameters_are_the_inputs_with_left_and_right_shared():
    assert ft.parameters(BASE) == [
        "tracing.A", "tracing.D", "avoidance.DF", "avoidance.DL+DR", "avoidance.DF2",
        "weight.DF", "weight.DL+DR",
    ]


def test_scaling_moves_the_input_sets_and_keeps_rules_and_outputs():
    texts = ft.scaled({"tracing.D": 1.25, "avoidance.DL+DR": 0.8}, BASE)
    tracing = fuzzynav.Engine.from_text(texts["tracing"], "fcl")
    hand = fuzzynav.Engine.load(REPO / "controllers" / "tracing.fcl")
    d = {t["name"]: t["parameters"] for t in tracing.inputs[1]["terms"]}
    d0 = {t["name"]: t["parameters"] for t in hand.inputs[1]["terms"]}
    assert d["ZZ"] == [-10.0, 0.0, 0.0, 1.0, 10.0, 0.0]
    # Clipped to the range: PB's shoulder stays at the end, 40 cm.
    assert d["PB"][-2] == 40.0 and d["PB"][0] == 25.0
    assert tracing.inputs[0] == hand.inputs[0]
    assert tracing.outputs == hand.outputs
    assert [r["text"] for r in tracing.rules] == [r["text"] for r in hand.rules]
    avoid = fuzzynav.Engine.from_text(texts["avoidance"], "fcl")
    dl = avoid.inputs[1]["terms"][0]["parameters"]
    dr = avoid.inputs[2]["terms"][0]["parameters"]
    assert dl == dr == [0.0, 1.0, 48.0, 1.0, 96.0, 0.0]
    with pytest.raises(fuzzynav.FuzzynavError, match="no parameter tracing.Q"):
        ft.scaled({"tracing.Q": 1.0}, BASE)
    # All scales 1: the hand-designed controllers, scene for scene.
    same = fuzzynav.campaign(3, 2, "clutter", controllers=ft.scaled({}, BASE))
    hand_run = fuzzynav.campaign(3, 2, "clutter", controllers=BASE)
    assert json.dumps(same["scenes"]) == json.dumps(hand_run["scenes"])


def test_the_score_rewards_reaching_and_penalises_collisions():
    s = ft.Settings(penalty=2.0, barn_weight=0.5)
    c = {"reports": [{"scenes": 10, "reached": 8, "scenes_with_collisions": 1},
                     {"scenes": 10, "reached": 10, "scenes_with_collisions": 0}]}
    barn = {"summary": {"metric": 0.4, "success": 0.9}}
    got = ft.score(c, barn, s)
    assert got["reached"] == pytest.approx(0.9)
    assert got["collision"] == pytest.approx(0.05)
    assert got["score"] == pytest.approx(((0.8 - 0.2) + 1.0) / 2 + 0.5 * 2 * 0.4)
    assert ft.score(c, None, s)["score"] == pytest.approx(0.8)


def test_a_tiny_search_writes_a_commented_controller_folder(local_ray, tmp_path):
    # The BARN term where the shared worlds are; the campaign alone without.
    barn = optional_conformance("barn/worlds")
    s = ft.Settings(classes=("rooms", "clutter"), scenes=2, rungs=2, trials=3,
                    barn_dir=str(barn) if barn else None, barn_worlds=1, base=BASE)
    r = ft.tune(s, storage=str(tmp_path / "ray"))
    assert r.trials == 3
    assert set(r.scales) == set(ft.parameters(BASE))
    assert all(s.low <= v <= s.high for v in r.scales.values())
    assert r.baseline, "the hand-designed sets are the first trial"
    if r.baseline["rungs"] == s.rungs:
        assert r.metrics["score"] >= r.baseline["score"]
    files = ft.write(r, str(tmp_path / "tuned"))
    text = open(files[1]).read()
    assert "Optuna TPE" in text and "ASHA" in text and "Rules: unchanged" in text
    assert f"score {r.metrics['score']:.4f}" in text
    again = ft.evaluate(str(tmp_path / "tuned"), s)
    assert again["score"] == pytest.approx(r.metrics["score"], abs=1e-9)
