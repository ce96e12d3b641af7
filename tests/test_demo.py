"`gift demo --quick` end to end: every artefact exists and agrees with the others."
import json, os
from pathlib import Path
from conftest import run_gift

def test_demo_quick_end_to_end(tmp_path):
    out = tmp_path / "demo"
    r = run_gift("demo", "--quick", "--out", out, "--seed", "2", timeout=900)      # a few minutes alone; a loaded CI machine is slower
    assert "report:" in r.stdout and "stage 9/9 analysis: done" in r.stdout, r.stdout
    for rel in ("glove_calibration.json", "dataset/meta/info.json", "retarget.json", "force_deployment.json", "force_reporting.json",
                "evaluation/protocol.json", "report.json", "report.md", "figures/ablation.png", "figures/ablation_table.md", "demo.log"):
        assert (out / rel).exists(), rel
    rep = json.loads((out / "report.json").read_text())
    logs = sorted((out / "evaluation" / "logs").glob("rollout-*.jsonl*"))
    assert len(rep["rollouts"]) == len(logs) >= 7 and rep["protocol_mismatch"] == [] and rep["schedule_deviations"] == []
    assert rep["force_source"].startswith("reporting calibration")
    md = (out / "report.md").read_text()
    assert "SMOKE RUN" in md and "## What the run found" in md
    assert "## Force reliance (pre-flight probe)" in md and "## The force channel" in md and "## Positive control" not in md
    fr = rep["force_reliance"]
    assert fr["dataset"].endswith("probe_dataset") and fr["policies"]["without_force"]["reliance_flex_per_n"] == [0.0, 0.0, 0.0]
    assert "Force reliance of with_force" in md and (out / "figures" / "force_reliance.png").exists()
    assert len(list((out / "evaluation" / "truth").glob("rollout-*.npz"))) == len(logs)
    assert json.loads((out / "evaluation" / "protocol.json").read_text())["primary_metric"] == "grip_force"
    for link in ("retarget.json", "evaluation/protocol.json", "report.json"): assert f"]({link})" in md, link
    from lerobot.datasets.lerobot_dataset import LeRobotDataset
    ds = LeRobotDataset("local/gift_cup", root=out / "dataset", video_backend="pyav")
    assert ds.num_episodes == 3 and ds[0]["observation.state"].shape == (13,)
    from gift.checkpoints import load_policy
    for v in ("with_force", "without_force", "vision_only"):
        assert load_policy(out / "policies" / v / "checkpoints" / "last")[3]["config"]["variant"] == v
    again = run_gift("demo", "--quick", "--out", out, "--seed", "2", timeout=900)                 # everything kept; the same report
    assert "stage 8/9 rollouts ..." in again.stdout and json.loads((out / "report.json").read_text())["rollouts"] == rep["rollouts"]
    assert "already done, kept" in again.stdout
    other = run_gift("demo", "--quick", "--out", out, "--seed", "3", check=False)
    assert other.returncode == 2 and "other settings" in other.stderr


def test_demo_quick_positive_control(tmp_path):
    ("The declared positive-control world runs through the same pipeline, as a seeds study of one seed with the world's "
     "recommended pair: its protocol declares the target-distance metric against the demonstrated hold and the verdict's "
     "tests; the seeds table is made again from the run folder alone.")
    out = tmp_path / "pc"
    r = run_gift("demo", "--quick", "--world", "positive-control", "--seeds", "2", "--out", out, timeout=900)
    assert "seeds 2 (positive-control world, force_target against without_force)" in r.stdout, r.stdout
    run = out / "seed-2"
    proto = json.loads((run / "evaluation" / "protocol.json").read_text())
    assert proto["primary_metric"] == "target_deviation" and proto["force_target_n"] is None
    assert proto["target_reference"] == "demonstrated" and proto["limit_stops"] == "failure"
    assert proto["verdict_tests"] == ["target_deviation", "slope", "reliance"]
    dh = proto["demonstrated_hold"]
    assert len(dh["per_episode_n"]) == len(dh["episodes"]) == 3 and 0.3 < dh["n"] < 5
    md = (run / "report.md").read_text()
    assert "## Positive control" in md and ("**PASSED**" in md or "**FAILED**" in md), md
    assert "## Emulated truth (not known to a lab)" in md and "meant to hold at 1.2 N" in md
    rep = json.loads((run / "report.json").read_text())
    assert rep["primary_metric"] == "target_deviation" and rep["target_comparison"]["target_n"] == dh["n"]
    assert set(rep["verdict"]["tests"]) == {"target_deviation", "slope"}          # the loop's arm is blind: no reliance
    table = json.loads((out / "seeds.json").read_text())
    assert table["seeds"] == 1 and table["rows"][0]["seed"] == 2 and (out / "seeds.md").exists()
    again = run_gift("seeds", run, "--out", tmp_path / "table")
    assert "# Seeds: positive-control world, force_target against without_force" in again.stdout, again.stdout
    assert json.loads((tmp_path / "table" / "seeds.json").read_text())["rows"] == table["rows"]
    other = run_gift("demo", "--quick", "--world", "positive-control", "--seeds", "2,3", "--out", out, check=False)
    assert other.returncode == 2 and "other settings" in other.stderr, other.stderr
