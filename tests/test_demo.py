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
    "The declared positive-control world runs through the same pipeline; its protocol declares the target-distance metric."
    out = tmp_path / "pc"
    r = run_gift("demo", "--quick", "--world", "positive-control", "--out", out, "--seed", "2", timeout=900)
    assert "positive-control world" in r.stdout, r.stdout
    proto = json.loads((out / "evaluation" / "protocol.json").read_text())
    assert proto["primary_metric"] == "target_deviation" and proto["force_target_n"] == 1.2
    md = (out / "report.md").read_text()
    assert "## Positive control" in md and ("**PASSED**" in md or "**FAILED**" in md), md
    rep = json.loads((out / "report.json").read_text())
    assert rep["primary_metric"] == "target_deviation" and rep["target_comparison"]["target_n"] == 1.2
