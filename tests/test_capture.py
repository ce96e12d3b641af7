"Capture survives a real SIGKILL: everything up to the last second is kept, and `gift capture recover` makes it whole."
import json, os, signal, subprocess, sys, time
from pathlib import Path
from conftest import run_gift

CAPTURE = """
import sys
from gift.sim.operator import capture_emulated
capture_emulated(sys.argv[1], seed=3, seconds=60.0)
"""

def test_sigkill_mid_capture_then_recover(tmp_path):
    folder = tmp_path / "session-kill"
    p = subprocess.Popen([sys.executable, "-c", CAPTURE, str(folder)])
    try:
        deadline = time.time() + 60
        while time.time() < deadline:
            segs = list((folder / "video").glob("seg-*.ts")) if (folder / "video").exists() else []
            if len(segs) >= 4: break
            time.sleep(0.1)
        time.sleep(0.5)
        p.send_signal(signal.SIGKILL); p.wait(timeout=10)
    finally:
        if p.poll() is None: p.kill()
    from gift.capture import load_session, session_images
    s = load_session(folder)
    assert s.recovered and not s.meta["complete"]
    n_before = len(s.glove["seq"])
    assert n_before > 1000
    r = run_gift("capture", "recover", folder)
    info = json.loads(r.stdout)
    assert info["recovered"] and info["glove_samples"] == n_before and info["frames"] >= 90
    s2 = load_session(folder)
    assert s2.meta["complete"] and len(s2.glove["seq"]) == n_before
    # the session's clock is simulated: the last kept sample is within a second (of glove time) of the newest frame kept
    assert abs(s2.glove["t_host"][-1] - s2.frames["t"].max()) < 1.0
    qa = run_gift("capture", "qa", folder, check=False)
    assert "recovered after an interruption" in qa.stdout and qa.returncode == 1
