"The walls of the design: cheap imports, no hardware at import time, an analysis free of torch and LeRobot."
import json, subprocess, sys

HEAVY = ("torch", "lerobot", "serial", "scservo_sdk", "aero_open_sdk", "cv2", "torchvision")

def imported_after(stmt):
    code = f"import sys; {stmt}; print(__import__('json').dumps(sorted({{m.split('.')[0] for m in sys.modules}})))"
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True).stdout
    return set(json.loads(out))

def test_import_gift_is_cheap():
    mods = imported_after("import gift")
    assert not mods & set(HEAVY + ("numpy", "pandas", "scipy", "matplotlib")), mods

def test_cli_help_imports_no_stage():
    mods = imported_after("import gift.cli")
    assert not mods & set(HEAVY + ("pandas", "scipy", "matplotlib")), mods

def test_analysis_runs_without_torch_lerobot_or_devices():
    mods = imported_after("import gift.stats, gift.figures, gift.protocol, gift.rollout_log")
    assert not mods & set(HEAVY), mods & set(HEAVY)

def test_deployment_path_imports_no_emulator():
    code = ("import sys, gift.rollouts, gift.runner, gift.force, gift.retarget, gift.hand, gift.arm, gift.camera, gift.gift_aero_so101, gift.gift_glove; "
            "print(__import__('json').dumps(sorted(m for m in sys.modules if m.startswith('gift'))))")
    mods = set(json.loads(subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True).stdout))
    assert not mods & {"gift.world", "gift.lab", "gift.hand_emulator", "gift.glove_emulator"}, mods

def test_lerobot_discovery_imports_no_device():
    "LeRobot's --*.discover_packages_path=gift imports every gift module: none may touch hardware or start an emulator on import."
    code = ("import importlib, pkgutil, threading, gift; [importlib.import_module(m.name) for m in pkgutil.iter_modules(gift.__path__, 'gift.')]; "
            "print(threading.active_count())")
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True).stdout
    assert out.strip() == "1", out
