import os, sys, subprocess
from pathlib import Path
import pytest

ROOT = Path(__file__).resolve().parents[1]
os.environ.setdefault("HF_HUB_OFFLINE", "1")
os.environ.setdefault("MPLBACKEND", "Agg")

def run_gift(*args, cwd=None, check=True, python=sys.executable, timeout=300):
    "Run the gift command line in a subprocess, as a user would."
    r = subprocess.run([python, "-m", "gift.cli", *map(str, args)], cwd=cwd, capture_output=True, text=True, timeout=timeout)
    if check and r.returncode != 0: raise AssertionError(f"gift {' '.join(map(str, args))} failed ({r.returncode}):\n{r.stdout}\n{r.stderr}")
    return r

@pytest.fixture
def gift():
    return run_gift

@pytest.fixture(scope="session")
def tiny_kit(tmp_path_factory):
    "Every artefact a rollout session needs, made on the emulators in seconds (gift.sim.operator.tiny_policy_kit)."
    from gift.sim.operator import tiny_policy_kit
    return tiny_policy_kit(tmp_path_factory.mktemp("kit"), camera_size=(48, 64))

def register_args(kit, out, *sets, probe=False):
    "`gift rollout register` over the tiny kit (`probe`: with the force-reliance pre-flight check on the kit's dataset)."
    args = ["rollout", "register", "--out", out, "--retarget", kit["retarget"], "--deployment-calibration", kit["deployment"],
            "--reporting-calibration", kit["reporting"], *([] if probe else ["--no-probe"])]
    for k, v in kit["checkpoints"].items(): args += ["--checkpoint", f"{k}={v}"]
    for s in sets: args += ["--set", s]
    return args
