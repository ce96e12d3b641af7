"`gift rollout` end to end on the emulated lab: register, run, a SIGKILL mid-rollout, resume, status, and the analysis of the folder."
import json, signal, subprocess, sys, time
from pathlib import Path
import pytest
from conftest import run_gift, register_args

# emulated sessions through the real drivers, whose hand SDK gives up on a reply after 10 ms of wall-clock time: beside
# the other tests on two cores a reply came late twice in three runs (hand reads failed 5 times); alone, never
pytestmark = pytest.mark.realtime

SHORT = ("rollouts_per_policy=2", "vision_only_rollouts=2", "control_every=3", "lift_timeout_s=1.0")

def test_register_run_status_stats(tiny_kit, tmp_path):
    proto = tmp_path / "eval" / "protocol.json"
    r = run_gift(*register_args(tiny_kit, proto, *SHORT, probe=True))
    assert "froze" in r.stdout and "7 artefacts hashed" in r.stdout, r.stdout          # the checkpoints, calibrations, retargeting, probe
    assert "force reliance, without_force: +0.0000 flex/N" in r.stdout and "ignores its force input (exactly 0)" in r.stdout, r.stdout
    r = run_gift("rollout", "run", "--protocol", proto, "--logs", tmp_path / "eval" / "logs", "--emulated", "--seed", "3")
    assert "rollout 7 (slot 7/7, S2, with_force)" in r.stdout, r.stdout
    assert "none (the protocol is complete)" in r.stdout
    st = run_gift("rollout", "status", "--protocol", proto, "--logs", tmp_path / "eval" / "logs")
    assert "7/7 slots done" in st.stdout and "vision_only: run 2, completed 2" in st.stdout, st.stdout
    again = run_gift("rollout", "run", "--protocol", proto, "--logs", tmp_path / "eval" / "logs", "--emulated", check=False)
    assert again.returncode == 0 and "none (the protocol is complete)" in again.stdout     # nothing more runs: no extensions
    run_gift("stats", tmp_path / "eval" / "logs", "--protocol", proto, "--json", tmp_path / "report.json")
    rep = json.loads((tmp_path / "report.json").read_text())
    assert len(rep["rollouts"]) == 7 and rep["protocol_mismatch"] == [] and rep["schedule_deviations"] == []
    assert rep["force_source"].startswith("reporting calibration")
    assert rep["ablation"]["vision_only_n"] == 2 and rep["ablation"]["control_n"] == 1
    assert rep["force_reliance"]["policies"]["without_force"]["reliance_flex_per_n"] == [0.0, 0.0, 0.0]
    assert set(rep["ceiling"]["with_force"]) == {"thumb", "index", "middle", "ring", "pinky"}

def test_sigkill_mid_rollout_then_resume(tiny_kit, tmp_path):
    proto = tmp_path / "protocol.json"
    run_gift(*register_args(tiny_kit, proto, "rollouts_per_policy=2", "vision_only_rollouts=0", "lift_timeout_s=30"))
    logs = tmp_path / "logs"
    p = subprocess.Popen([sys.executable, "-m", "gift.cli", "rollout", "run", "--protocol", str(proto), "--logs", str(logs), "--emulated"],
                         stdout=subprocess.PIPE, stderr=subprocess.STDOUT)
    part = logs / "rollout-0001.jsonl.part"
    try:
        deadline = time.time() + 240
        while time.time() < deadline and not (part.exists() and part.read_bytes().count(b"\n") > 150): time.sleep(0.05)
        assert part.exists(), p.stdout.read().decode() if p.poll() is not None else "no log appeared"
        p.send_signal(signal.SIGKILL); p.wait(timeout=10)
    finally:
        if p.poll() is None: p.kill()
    assert part.exists() and not (logs / "rollout-0001.jsonl").exists()             # a half-written log is never a complete one
    r = run_gift("rollout", "run", "--protocol", proto, "--logs", logs, "--emulated", "--count", "1")
    assert "next: rollout 2, slot 1 with_force" in r.stdout, r.stdout                 # the killed slot runs again, as rollout 2
    st = run_gift("rollout", "status", "--protocol", proto, "--logs", logs)
    assert "1/4 slots done" in st.stdout and "excluded rollout 1 (with_force): truncated log" in st.stdout, st.stdout
    run_gift("stats", logs, "--protocol", proto, "--json", tmp_path / "report.json")
    rep = json.loads((tmp_path / "report.json").read_text())
    assert [x["rollout"] for x in rep["excluded"]] == [1] and "truncated" in rep["excluded"][0]["reason"]

def test_refuses_an_edited_protocol_and_unplugged_devices(tiny_kit, tmp_path):
    proto = tmp_path / "protocol.json"
    run_gift(*register_args(tiny_kit, proto, "rollouts_per_policy=1", "vision_only_rollouts=0"))
    raw = json.loads(proto.read_text()); raw["contact_threshold_n"] = 0.2
    edited = tmp_path / "edited.json"; edited.write_text(json.dumps(raw))
    r = run_gift("rollout", "run", "--protocol", edited, "--logs", tmp_path / "logs", "--emulated", check=False)
    assert r.returncode == 2 and "edited after it was written" in r.stderr, r.stderr
    unfrozen = dict(raw, contact_threshold_n=0.3, frozen_at=None); unfrozen.pop("sha256")
    (tmp_path / "unfrozen.json").write_text(json.dumps(unfrozen))
    r = run_gift("rollout", "run", "--protocol", tmp_path / "unfrozen.json", "--logs", tmp_path / "logs", "--emulated", check=False)
    assert r.returncode == 2 and "no recorded sha256" in r.stderr, r.stderr                # a protocol without its hash is refused
    from gift.protocol import load_protocol, save_protocol
    import dataclasses
    save_protocol(dataclasses.replace(load_protocol(proto), frozen_at=None), tmp_path / "unfrozen.json")   # hashed, never frozen
    r = run_gift("rollout", "run", "--protocol", tmp_path / "unfrozen.json", "--logs", tmp_path / "logs", "--emulated", check=False)
    assert r.returncode == 2 and "not frozen" in r.stderr, r.stderr
    r = run_gift("rollout", "run", "--protocol", proto, "--logs", tmp_path / "logs", "--hand", "/dev/gift-no-hand", "--arm", "/dev/gift-no-arm",
                 "--camera", str(tmp_path / "no-camera.mp4"), check=False)
    assert r.returncode == 2 and "Fix:" in r.stderr and "Traceback" not in r.stderr, r.stderr
    assert not (tmp_path / "logs").exists() or not list((tmp_path / "logs").iterdir())
