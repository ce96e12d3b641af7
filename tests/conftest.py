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
    "Every artefact a rollout session needs, made on the emulators in seconds: tiny policies (two training steps), retargeting, force calibrations."
    from gift.sim.operator import capture_emulated
    from gift.dataset import build_dataset
    from gift.sim.operator import calibrate_glove_emulated
    from gift.policy import TrainConfig, train
    from gift.retarget import Retargeter, default_anchors, save_retarget
    from gift.sim.operator import calibrate_force_emulated
    d = tmp_path_factory.mktemp("kit")
    cal = calibrate_glove_emulated(d / "glove.json", seed=0)
    build_dataset([capture_emulated(d / "s0", seed=0, seconds=3.0, calibration_path=cal, camera_size=(48, 64))], d / "ds", progress=False)
    base = TrainConfig.small(dataset_root=str(d / "ds"), steps=2, save_every=2, batch_size=4, chunk_size=10, n_action_steps=10)
    ck = {v: train(base.with_variant(v), d / v, progress=False)["checkpoint"] for v in ("with_force", "without_force", "vision_only")}
    rt = save_retarget(Retargeter(default_anchors()), d / "retarget.json")
    dep, rep = calibrate_force_emulated(d, rt, seed=1)
    return dict(dir=d, checkpoints=ck, retarget=rt, deployment=dep, reporting=rep)

def register_args(kit, out, *sets, probe=False):
    "`gift rollout register` over the tiny kit (`probe`: with the force-reliance pre-flight check on the kit's dataset)."
    args = ["rollout", "register", "--out", out, "--retarget", kit["retarget"], "--deployment-calibration", kit["deployment"],
            "--reporting-calibration", kit["reporting"], *([] if probe else ["--no-probe"])]
    for k, v in kit["checkpoints"].items(): args += ["--checkpoint", f"{k}={v}"]
    for s in sets: args += ["--set", s]
    return args
