"""fuzzynav.Scenario and fuzzynav.run: the same missions as `fuzzynav run`."""

import json
import subprocess

import numpy as np
import pytest

import fuzzynav
from conftest import REPO

HEADER = (
    "cycle,t_s,true_x_m,true_y_m,true_theta_rad,est_x_m,est_y_m,est_theta_rad,"
    "segment,a_deg,d_cm,df,dl,dr,df2,k,st,vt,sa,va,s,v,left_dac,right_dac,mode,"
    "deviation_m,est_deviation_m,clearance_m,collisions,guarded,reflex"
).split(",")


def test_the_default_run_reaches_its_goal_with_a_columnar_trajectory():
    r = fuzzynav.run()
    s = r["summary"]
    assert s["reached"] and s["collisions"] == 0
    assert s["profile"] == "fuzzynav"
    t = r["trajectory"]
    assert list(t) == HEADER
    n = len(t["cycle"])
    assert n == s["cycles"] or n == s["cycles"] + 1
    assert all(len(v) == n for v in t.values())
    assert isinstance(t["true_x_m"], np.ndarray) and t["true_x_m"].dtype == np.float64
    # Fig. 24: an unmapped box on the path, avoided.
    assert {"tracing", "avoiding"} <= set(t["mode"]) <= {"tracing", "avoiding", "arrived"}
    assert np.all(np.diff(t["t_s"]) > 0)


def test_a_run_matches_the_command_lines(tmp_path, fuzzynav_bin):
    scenario = REPO / "scenarios" / "fig24_unmapped_box.toml"
    if not scenario.exists():
        scenario = sorted((REPO / "scenarios").glob("*.toml"))[0]
    out = subprocess.run(
        [fuzzynav_bin, "run", str(scenario), "--json", "--profile", "thesis", "--seed", "5",
         "--out", str(tmp_path / "out")],
        capture_output=True, text=True,
    )
    cli = json.loads(out.stdout)
    py = fuzzynav.run(fuzzynav.Scenario.load(scenario), profile="thesis", seed=5)
    cli.pop("written")
    assert json.dumps(py["summary"], sort_keys=True) == json.dumps(cli, sort_keys=True)
    csv = (tmp_path / "out" / "trajectory.csv").read_text().splitlines()
    last = csv[-1].split(",")
    t = py["trajectory"]
    assert len(csv) - 1 == len(t["cycle"])
    assert float(last[2]) == t["true_x_m"][-1] and last[24] == t["mode"][-1]


def test_scenarios_load_from_text_files_and_campaigns():
    text = (
        'name = "corridor"\ngoal = [5.0, 2.0]\n[arena]\nwidth = 6.0\nheight = 4.0\n'
        "[robot]\nstart = { x = 1.0, y = 2.0 }\n"
    )
    s = fuzzynav.Scenario.from_toml(text)
    assert s.name == "corridor" and s.waypoints == [(5.0, 2.0)] and s.arena == (6.0, 4.0)
    assert s.start[:2] == (1.0, 2.0)
    r = fuzzynav.run(s, record=False, max_time=200.0)
    assert r["summary"]["reached"] and "trajectory" not in r
    c = fuzzynav.Scenario.campaign(12, "clutter")
    assert c.name == "campaign clutter scene 12"
    one = fuzzynav.run(c, record=False)["summary"]
    shard = fuzzynav.campaign_shard("clutter", 12, 0, 1)[0]
    assert one["outcome"]["kind"] == shard["outcome"] or one["reached"] == shard["reached"]
    assert one["time_s"] == shard["time_s"]


def test_mission_errors_say_what_and_where(tmp_path):
    with pytest.raises(fuzzynav.FuzzynavError, match=r"bad\.toml:3:9: invalid type"):
        fuzzynav.Scenario.from_toml('goal = [1.0, 1.0]\n[arena]\nwidth = "wide"\n', "bad.toml")
    bad = tmp_path / "bad.toml"
    bad.write_text("goal = [1.0, 1.0]\nwidth = = 3\n")
    with pytest.raises(fuzzynav.FuzzynavError, match=r"bad\.toml:2:\d+"):
        fuzzynav.Scenario.load(bad)
    with pytest.raises(fuzzynav.FuzzynavError, match="profile"):
        fuzzynav.run(profile="fast")
    with pytest.raises(fuzzynav.FuzzynavError, match="not a folder"):
        fuzzynav.run(controllers=tmp_path / "none")
    broken = tmp_path / "ctl"
    broken.mkdir()
    for f in ("tracing.fcl", "avoidance.fcl", "weight.fcl"):
        (broken / f).write_text((REPO / "controllers" / f).read_text())
    (broken / "weight.fcl").write_text("FUNCTION_BLOCK weight\nVAR_INPUT\n DF : REAL\n")
    with pytest.raises(fuzzynav.FuzzynavError, match=r"weight\.fcl:\d+:\d+"):
        fuzzynav.run(controllers=broken)
    with pytest.raises(fuzzynav.FuzzynavError, match="class"):
        fuzzynav.Scenario.campaign(1, "mountains")
