"The built dataset is plain LeRobot: it loads with LeRobotDataset and trains with LeRobot's own trainer."
import os
from pathlib import Path
import pytest
from conftest import run_gift

@pytest.fixture(scope="module")
def dataset(tmp_path_factory):
    from gift.sim.operator import capture_emulated
    from gift.sim.operator import calibrate_glove_emulated
    d = tmp_path_factory.mktemp("ds")
    cal = calibrate_glove_emulated(d / "glove.json", seed=0)
    sessions = [capture_emulated(d / f"s{k}", seed=k, seconds=2.5, calibration_path=cal) for k in range(2)]
    r = run_gift("dataset", "build", *sessions, "--out", d / "dataset")
    assert "2 episodes" in r.stdout
    return d / "dataset"

def test_lerobot_trainer_trains_on_it(dataset, tmp_path):
    os.environ["HF_HUB_OFFLINE"] = "1"
    from lerobot.configs.default import DatasetConfig
    from lerobot.configs.train import TrainPipelineConfig
    from lerobot.policies.act.configuration_act import ACTConfig
    from lerobot.scripts.lerobot_train import train
    pol = ACTConfig(device="cpu", push_to_hub=False, pretrained_backbone_weights=None, chunk_size=10, n_action_steps=10,
                    dim_model=64, n_heads=4, dim_feedforward=128, n_encoder_layers=1, n_decoder_layers=1, n_vae_encoder_layers=1, latent_dim=8)
    cfg = TrainPipelineConfig(dataset=DatasetConfig(repo_id="local/gift_cup", root=str(dataset), video_backend="pyav"), policy=pol,
                              output_dir=tmp_path / "train", steps=3, batch_size=4, num_workers=0, log_freq=1, save_freq=3, seed=0)
    train(cfg)
    assert (tmp_path / "train" / "checkpoints" / "000003" / "pretrained_model" / "model.safetensors").exists()

def test_gift_train_run_all_trains_the_three_together(dataset, tmp_path):
    "`gift train run --variant all`: three checkpoints from one loop, the same except the variant, as trained alone."
    r = run_gift("train", "run", "--dataset", dataset, "--variant", "all", "--small", "--steps", "2", "--out", tmp_path / "all")
    for v in ("with_force", "without_force", "vision_only"):
        assert f"{v}: checkpoint" in r.stdout and (tmp_path / "all" / v / "checkpoints" / "last").exists(), r.stdout
    run_gift("train", "compare", tmp_path / "all" / "with_force" / "checkpoints" / "last",
             tmp_path / "all" / "vision_only" / "checkpoints" / "last")
    alone = run_gift("train", "run", "--dataset", dataset, "--variant", "vision_only", "--small", "--steps", "2",
                     "--out", tmp_path / "alone")
    together = r.stdout.split("vision_only: checkpoint")[1]
    assert alone.stdout.split("final loss ")[1] == together.split("final loss ")[1], (alone.stdout, r.stdout)
