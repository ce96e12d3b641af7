"`gift emulate glove` as a person uses it: the first line names the port; the real driver reads it; Ctrl-C stops it."
import os, signal, subprocess, sys, time
import pytest
from gift.glove import GloveDriver

pytestmark = pytest.mark.realtime  # wall-clock emulators behind the real drivers' timeouts: alone, not beside a training

def test_emulate_glove_serves_a_real_port():
    p = subprocess.Popen([sys.executable, "-m", "gift.cli", "emulate", "glove", "--seed", "2"], stdout=subprocess.PIPE, text=True)
    try:
        first = p.stdout.readline().strip()
        assert first.startswith("glove="), first
        with GloveDriver(first.split("=", 1)[1]) as g:
            assert g.identity["rate_hz"] == 500
            s = g.read_for(0.5)
            assert len(s) > 150 and sum(g.faults.values()) == 0
        p.send_signal(signal.SIGINT)
        assert p.wait(timeout=10) == 0
        assert "stopped" in p.stdout.read()
    finally:
        if p.poll() is None: p.kill()

def test_emulate_lab_serves_every_device():
    from gift.hand import HandDriver
    from gift.arm import ArmDriver
    p = subprocess.Popen([sys.executable, "-m", "gift.cli", "emulate", "lab", "--seed", "1"], stdout=subprocess.PIPE, text=True)
    try:
        lines = dict(p.stdout.readline().strip().split("=", 1) for _ in range(5))
        assert set(lines) == {"glove", "hand", "arm", "camera", "camera_stream"}
        with HandDriver(lines["hand"]) as h:
            h.command([50, 50, 100, 144, 144, 144, 144]); time.sleep(1.0)
            assert abs(h.read().position_deg[3] - 144) < 2
        with ArmDriver(lines["arm"]) as a:
            assert a.pose().shape == (5,)
        with GloveDriver(lines["glove"]) as g:
            assert g.identity["glove_id"]
        deadline = time.time() + 5
        while not os.path.exists(lines["camera"]) and time.time() < deadline: time.sleep(0.1)
        assert os.path.getsize(lines["camera"]) > 0
        from lerobot.cameras.zmq import ZMQCamera, ZMQCameraConfig
        host, port = lines["camera_stream"].removeprefix("tcp://").split(":")
        cam = ZMQCamera(ZMQCameraConfig(server_address=host, port=int(port), camera_name="head", width=128, height=96, fps=30))
        cam.connect(); assert cam.read_latest().shape == (96, 128, 3); cam.disconnect()
        p.send_signal(signal.SIGINT)
        assert p.wait(timeout=10) == 0
    finally:
        if p.poll() is None: p.kill()
