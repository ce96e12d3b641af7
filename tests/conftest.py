import os, sys, subprocess
from pathlib import Path
import pytest

ROOT = Path(__file__).resolve().parents[1]
os.environ.setdefault("HF_HUB_OFFLINE", "1")
os.environ.setdefault("MPLBACKEND", "Agg")

def run_gift(*args, cwd=None, check=True, python=sys.executable):
    "Run the gift command line in a subprocess, as a user would."
    r = subprocess.run([python, "-m", "gift.cli", *map(str, args)], cwd=cwd, capture_output=True, text=True, timeout=300)
    if check and r.returncode != 0: raise AssertionError(f"gift {' '.join(map(str, args))} failed ({r.returncode}):\n{r.stdout}\n{r.stderr}")
    return r

@pytest.fixture
def gift():
    return run_gift
