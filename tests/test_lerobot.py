"LeRobot's own commands drive the emulated lab through the kit's LeRobot devices (gift_glove, gift_aero_so101)."
import os, shutil, signal, subprocess, sys
from pathlib import Path
import numpy as np
import pytest

SEED = 5
# the lab runs on wall-clock time and the Feetech bus gives up on a reply after about 50 ms: alone, not beside a training
pytestmark = pytest.mark.realtime
BIN = Path(sys.executable).parent

@pytest.fixture(scope="module")
def lab(tmp_path_factory):
    "The emulated lab on wall-clock time in its own process, and the kit's calibrations for it where LeRobot looks for them."
    from gift.sim.operator import emulated_kit
    d = tmp_path_factory.mktemp("lerobot")
    kit = emulated_kit(d / "kit", seed=SEED)
    robots, teleops = d / "calibration" / "robots", d / "calibration" / "teleoperators"
    robots.mkdir(parents=True); teleops.mkdir(parents=True)
    shutil.copy(kit["retarget"], robots / "lab.retarget.json"); shutil.copy(kit["force"], robots / "lab.force.json")
    shutil.copy(kit["glove"], teleops / "glove.json")
    p = subprocess.Popen([sys.executable, "-m", "gift.cli", "emulate", "lab", "--seed", str(SEED)], stdout=subprocess.PIPE, text=True)
    try:
        ports = dict(p.stdout.readline().strip().split("=", 1) for _ in range(5))
        yield dict(dir=d, kit=kit, ports=ports, robots=robots, teleops=teleops)
    finally:
        p.send_signal(signal.SIGINT)
        try: p.wait(timeout=10)
        except subprocess.TimeoutExpired: p.kill()

def device_args(lab):
    host, port = lab["ports"]["camera_stream"].removeprefix("tcp://").split(":")
    cams = f"{{head: {{type: zmq, server_address: {host}, port: {port}, camera_name: head, width: 128, height: 96, fps: 30}}}}"
    return ["--robot.discover_packages_path=gift.lerobot", "--robot.type=gift_aero_so101", "--robot.id=lab", f"--robot.calibration_dir={lab['robots']}",
            f"--robot.hand_port={lab['ports']['hand']}", f"--robot.arm_port={lab['ports']['arm']}", "--robot.arm_pose=grasp",
            "--robot.arm_speed_deg_s=60", f"--robot.cameras={cams}",
            "--teleop.discover_packages_path=gift.lerobot", "--teleop.type=gift_glove", "--teleop.id=glove", f"--teleop.calibration_dir={lab['teleops']}",
            f"--teleop.port={lab['ports']['glove']}", "--teleop.rate_hz=30"]

def lerobot(cmd, *args, home):
    env = dict(os.environ, HF_HUB_OFFLINE="1", HF_LEROBOT_HOME=str(home))
    return subprocess.run([str(BIN / cmd), *args], capture_output=True, text=True, timeout=240, env=env)

def test_lerobot_teleoperate(lab):
    r = lerobot("lerobot-teleoperate", *device_args(lab), "--teleop_time_s=4", "--fps=30", home=lab["dir"] / "home")
    assert r.returncode == 0, r.stdout[-3000:] + r.stderr[-3000:]
    assert "Teleop loop time" in r.stdout and "lab GiftAeroSO101 disconnected" in r.stderr   # ran its loop, and closed the devices cleanly

def test_lerobot_record_then_load(lab):
    from lerobot.datasets.lerobot_dataset import LeRobotDataset
    from gift.spec import ACTION_NAMES
    root = lab["dir"] / "recorded"
    r = lerobot("lerobot-record", *device_args(lab), "--dataset.repo_id=local/gift_teleop", f"--dataset.root={root}", "--dataset.no_stamp=true",
                "--dataset.num_episodes=1", "--dataset.episode_time_s=7", "--dataset.reset_time_s=0", "--dataset.fps=30",
                "--dataset.single_task=grasp and hold the cup", "--dataset.push_to_hub=false", "--play_sounds=false", home=lab["dir"] / "home")
    assert r.returncode == 0, r.stdout[-3000:] + r.stderr[-3000:]
    ds = LeRobotDataset("local/gift_teleop", root=root, video_backend="pyav")
    assert ds.meta.robot_type == "gift_aero_so101" and ds.num_episodes == 1 and ds.num_frames > 100
    assert ds.meta.features["action"]["names"] == ACTION_NAMES
    names = ds.meta.features["observation.state"]["names"]
    assert "index_tendon.pos" in names and "thumb.force_n" in names and "wrist_flex.pos" in names
    item = ds[len(ds) // 2]
    assert tuple(item["observation.images.head"].shape) == (3, 96, 128)
    act = np.stack([ds[i]["action"].numpy() for i in range(0, len(ds), 5)])
    state = np.stack([ds[i]["observation.state"].numpy() for i in range(0, len(ds), 5)])
    assert np.ptp(act[:, 1]) > 0.3                                     # the wearer's index closed and opened
    assert np.ptp(state[:, names.index("index_tendon.pos")]) > 30     # and the robot's index followed
    assert state[:, names.index("index.force_n")].max() > 0.3          # on the cup, with a force estimate
    assert (state[:, [names.index(f"{f}.force_n") for f in ("thumb", "index")]] >= 0).all()

def test_gift_teleop_emulated(lab, gift):
    r = gift("teleop", "--emulated", "--seed", str(SEED), "--kit", lab["dir"] / "kit", "--seconds", "7", "--rate", "50")
    out = r.stdout
    assert "glove N / estimate N" in out and "steps at" in out, out
    line = next(l for l in out.splitlines() if l.strip().startswith("thumb") and "glove peak" in l)
    assert "no contact" not in line

def test_gift_teleop_needs_its_ports(gift, tmp_path):
    r = gift("teleop", "--glove", "/dev/null", check=False)
    assert r.returncode == 2 and "--hand" in r.stderr
