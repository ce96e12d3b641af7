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

@pytest.fixture(scope="module")
def kit_policies(lab):
    "Two kit checkpoints on demonstrations from this lab's world at its camera's size: absolute targets (LeRobot can serve them) and relative ones."
    from gift.dataset import build_dataset
    from gift.train_config import TrainConfig
    from gift.training import train_together
    from gift.sim.operator import capture_emulated
    d = lab["dir"] / "policies"
    sessions = [capture_emulated(d / f"s{k}", seed=SEED + k, seconds=8.0, calibration_path=lab["kit"]["glove"]) for k in range(2)]
    build_dataset(sessions, d / "ds", progress=False)
    small = dict(dataset_root=str(d / "ds"), chunk_size=10, n_action_steps=10, batch_size=8)
    cfgs = {"absolute": TrainConfig.small(**small, steps=400, save_every=400, relative_actions=False),
            "relative": TrainConfig.small(**small, steps=2, save_every=2)}
    trained = train_together(list(cfgs.values()), [d / k for k in cfgs], progress=False)
    return {k: Path(r["checkpoint"]) / "pretrained_model" for k, r in zip(cfgs, trained)}

def rollout_args(lab, ckpt, root):
    robot = [a for a in device_args(lab) if a.startswith("--robot.")]
    return [*robot, "--robot.observation_space=policy", f"--robot.policy_path={ckpt}", f"--policy.path={ckpt}", "--device=cpu",
            "--strategy.type=episodic", "--dataset.repo_id=local/rollout_gift", f"--dataset.root={root}", "--dataset.num_episodes=1",
            "--dataset.episode_time_s=6", "--dataset.reset_time_s=0", "--dataset.fps=30", "--dataset.video=false", "--fps=30",
            "--dataset.single_task=grasp and hold the cup", "--dataset.push_to_hub=false", "--play_sounds=false"]

def test_lerobot_rollout_serves_a_kit_checkpoint_as_the_kit_does(lab, kit_policies):
    "LeRobot's own rollout loop on the kit's robot: the hand closes on the cup, and every action is the one the kit's runner serves for the same observation."
    import torch
    from lerobot.datasets.lerobot_dataset import LeRobotDataset
    from gift.runner import PolicyRunner
    from gift.spec import CONTACT_N, FLEX_DIMS, FORCE_DIMS, GRIP_FINGERS
    root = lab["dir"] / "rolled"
    r = lerobot("lerobot-rollout", *rollout_args(lab, kit_policies["absolute"], root), home=lab["dir"] / "home")
    assert r.returncode == 0, r.stdout[-3000:] + r.stderr[-3000:]
    assert "Could not return to initial position" in r.stderr           # the observation sent back as an action: refused
    ds = LeRobotDataset("local/rollout_gift", root=root)
    items = [ds[i] for i in range(len(ds))]
    state = np.stack([it["observation.state"].numpy() for it in items])
    action = np.stack([it["action"].numpy() for it in items])
    assert len(ds) > 100, len(ds)
    np.testing.assert_allclose(state[1:, FLEX_DIMS], action[:-1], atol=1e-6)             # it observes the command it was sent
    runner = PolicyRunner(kit_policies["absolute"], synchronous=True)
    served = []
    for it in items:
        image = (it["observation.images.head"] * 255).round().to(torch.uint8).permute(1, 2, 0).numpy()
        served.append(runner.step(image, it["observation.state"][FORCE_DIMS].numpy()))
    runner.close()
    np.testing.assert_allclose(np.stack(served), action, atol=1e-5)
    grip = state[:, FORCE_DIMS][:, list(GRIP_FINGERS)].mean(1)
    assert grip.max() > CONTACT_N, (action.max(0), action.mean(0), grip.max())          # the hand closed on the cup

def test_lerobot_rollout_refuses_a_relative_action_checkpoint(lab, kit_policies):
    "The CPU recipe's relative actions: LeRobot's synchronous engine would re-anchor a cached chunk each tick, and says so."
    r = lerobot("lerobot-rollout", *rollout_args(lab, kit_policies["relative"], lab["dir"] / "refused"), home=lab["dir"] / "home")
    assert r.returncode != 0
    assert "SyncInferenceEngine does not support policies with relative actions" in r.stdout + r.stderr
