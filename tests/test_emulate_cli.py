"`gift emulate glove` as a person uses it: the first line names the port; the real driver reads it; Ctrl-C stops it."
import os, signal, subprocess, sys, time
from gift.glove import GloveDriver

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
