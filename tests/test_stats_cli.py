"`gift stats` end to end on raw rollout logs, as a person runs it after a session."
import json
import numpy as np
from gift.stats import write_synthetic_log
from gift.protocol import Protocol, create_session_key, freeze_protocol, protocol_hash, read_session_key
from gift.rollout_log import RolloutLogWriter

def make_session(folder, protocol_sha, n=16, seed=0, key=None):
    rng = np.random.default_rng(seed)
    for k in range(1, n + 1):
        pol = ("with_force", "without_force")[(k - 1) % 2]
        hold = float(rng.normal(1.2 if pol == "with_force" else 2.5, 0.2))
        write_synthetic_log(folder, k, "S1", pol, hold, peak_n=5.0, seed=k, protocol_sha256=protocol_sha, finalise=(k != 7), key=key)

def test_stats_on_logs_with_a_crash(tmp_path, gift):
    p = freeze_protocol(Protocol(rollouts_per_policy=8), tmp_path / "protocol.json")
    create_session_key(tmp_path / "protocol.json")
    logs = tmp_path / "logs"; make_session(logs, protocol_hash(p), key=read_session_key(tmp_path / "protocol.json"))
    r = gift("stats", logs, "--protocol", tmp_path / "protocol.json", "--json", tmp_path / "r.json", "--out", tmp_path / "fig")
    rep = json.loads((tmp_path / "r.json").read_text())
    assert [x["rollout"] for x in rep["excluded"]] == [7] and rep["excluded"][0]["reason"].startswith("truncated log")
    assert len(rep["rollouts"]) == 16 and rep["protocol_mismatch"] == []
    assert rep["policies"]["with_force"]["n"] == 7 and rep["policies"]["without_force"]["n"] == 8
    fc = rep["force_comparison"]
    assert fc["p"] < 0.01 and fc["reduction"] > 0.3 and rep["headline"] == "force_regulation"
    assert rep["transient_peaks"]["with_force"]["censored"] == 7 and rep["transient_peaks"]["with_force"]["median_n"] is None
    for f in ("ablation.png", "ablation_table.tex", "ablation_table.md", "force_traces.png"):
        assert (tmp_path / "fig" / f).stat().st_size > 0
    assert "rollout 7: truncated log" in r.stdout

def test_logs_under_another_protocol_are_flagged(tmp_path, gift):
    logs = tmp_path / "logs"; make_session(logs, "0" * 64, n=6)
    r = gift("stats", logs, "--json", tmp_path / "r.json", check=False)
    assert r.returncode == 2 and "recorded under another protocol" in r.stderr and not (tmp_path / "r.json").exists()
    r = gift("stats", logs, "--json", tmp_path / "r.json", "--allow-other-protocol")
    rep = json.loads((tmp_path / "r.json").read_text())
    assert len(rep["protocol_mismatch"]) == 6 and "another protocol" in r.stdout

def test_bad_inputs_give_clear_errors(tmp_path, gift):
    r = gift("stats", tmp_path / "nope", check=False)
    assert r.returncode == 2 and "not found" in r.stderr and "Fix:" in r.stderr
    (tmp_path / "empty").mkdir()
    r = gift("stats", tmp_path / "empty", check=False)
    assert r.returncode == 2 and "no rollout logs" in r.stderr
    bad = tmp_path / "p.json"; bad.write_text('{"schema": "gift.protocol", "version": 0}')
    r = gift("stats", "--example", "--protocol", bad, "--json", tmp_path / "x.json", check=False)
    assert r.returncode == 2 and "schema version 0 is not supported" in r.stderr
    r = gift("stats", check=False)
    assert r.returncode != 0 and "give INPUT" in r.stderr

def test_interrupted_and_edited_logs_are_reported(tmp_path, gift):
    logs = tmp_path / "logs"; make_session(logs, None, n=6)
    w = RolloutLogWriter(logs, 7, "S1", "with_force"); w.end("watchdog", "control loop stalled"); w.label("no_grasp")
    f = logs / "rollout-0002.jsonl"; f.write_text(f.read_text().replace('"outcome":"held"', '"outcome":"dropped"'))
    rep = json.loads(gift("stats", logs, "--json", tmp_path / "r.json").stdout and (tmp_path / "r.json").read_text())
    assert len(rep["excluded"]) == 7 and rep["verification"]["unverified"] == [1, 2, 3, 4, 5, 6, 7]   # no key: none counted
    rep = json.loads(gift("stats", logs, "--count-unverified", "--json", tmp_path / "r.json").stdout and (tmp_path / "r.json").read_text())
    reasons = {x["rollout"]: x["reason"] for x in rep["excluded"]}
    assert reasons[7].startswith("interrupted (watchdog)") and reasons[2].startswith("log edited after recording")
    assert rep["verification"]["unverified_counted"] is True


def test_rollout_plan_from_a_pilot_then_register_with_it(tmp_path, gift, tiny_kit):
    ("`gift rollout plan` on a pilot's logs: the rollouts per arm for power 0.8, written as a plan that registration "
     "freezes as the protocol's sample-size rationale.")
    from conftest import register_args
    p = freeze_protocol(Protocol(rollouts_per_policy=8), tmp_path / "pilot.json")
    create_session_key(tmp_path / "pilot.json")
    logs = tmp_path / "logs"; make_session(logs, protocol_hash(p), key=read_session_key(tmp_path / "pilot.json"))
    r = gift("rollout", "plan", "--pilot", logs, "--protocol", tmp_path / "pilot.json", "--reps", "200",
             "--out", tmp_path / "plan.json")
    plan = json.loads((tmp_path / "plan.json").read_text())
    assert 2 <= plan["n"] <= 6 and plan["achieved"] >= 0.8 and plan["tests"] == ["grip_force"], plan
    assert f"{plan['n']} rollouts per arm" in r.stdout
    gift(*register_args(tiny_kit, tmp_path / "study.json"), "--plan", tmp_path / "plan.json")
    study = json.loads((tmp_path / "study.json").read_text())
    assert study["rollouts_per_policy"] == plan["n"] and study["sample_size"]["pilot_source"] == str(logs)
    bad = gift(*register_args(tiny_kit, tmp_path / "other.json", "rollouts_per_policy=30"), "--plan",
               tmp_path / "plan.json", check=False)
    assert bad.returncode == 2 and "contradicts the plan" in bad.stderr, bad.stderr
