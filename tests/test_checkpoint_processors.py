"A kit checkpoint is a LeRobot policy: plain LeRobot (its policy, its pipelines, the kit's registered step module alone) serves what the kit's runner serves."
import json, subprocess, sys, textwrap
from pathlib import Path
import numpy as np
import pytest
from gift.spec import FORCE_TARGET, VARIANTS

KINDS = [*VARIANTS, FORCE_TARGET]

@pytest.fixture(scope="module")
def checkpoints(tiny_kit, tmp_path_factory):
    "Every variant under the CPU recipe (relative actions, a frozen cached backbone) and under the paper's transforms (absolute targets, the backbone trained), two steps each on the tiny kit's dataset."
    from gift.train_config import TrainConfig
    from gift.training import train_together
    d = tmp_path_factory.mktemp("recipes")
    size = dict(dataset_root=str(tiny_kit["dataset"]), steps=2, save_every=2, batch_size=4, chunk_size=10, n_action_steps=10)
    recipes = {"cpu": TrainConfig.small(**size),
               "paper": TrainConfig(**size, dim_model=64, n_heads=4, dim_feedforward=128, n_encoder_layers=1, n_vae_encoder_layers=1, latent_dim=8)}
    cfgs = {(r, v): c.with_variant(v) for r, c in recipes.items() for v in KINDS}
    trained = train_together(list(cfgs.values()), [d / f"{r}-{v}" for r, v in cfgs], progress=False)
    return {k: Path(t["checkpoint"]) / "pretrained_model" for k, t in zip(cfgs, trained)}

PLAIN = textwrap.dedent('''
    import json, sys
    import numpy as np, torch
    import gift.lerobot.steps                       # what LeRobot's plugin discovery imports: the kit's registered steps
    from lerobot.policies.act.modeling_act import ACTPolicy
    from lerobot.policies.factory import make_pre_post_processors
    cases = json.load(open(sys.argv[1]))
    out = {}
    for name, case in cases.items():
        policy = ACTPolicy.from_pretrained(case["checkpoint"]).eval()
        pre, post = make_pre_post_processors(policy.config, pretrained_path=case["checkpoint"])
        got = []
        for obs in case["observations"]:
            policy.reset()
            o = {"observation.images.head": torch.tensor(obs["image"]), "observation.state": torch.tensor(obs["state"]), "task": "grasp and hold the cup"}
            with torch.no_grad(): got.append(post(policy.select_action(pre(o)))[0].tolist())
        out[name] = got
    print(json.dumps(dict(actions=out, gift_modules=sorted(m for m in sys.modules if m.startswith("gift")))))
''')

def test_plain_lerobot_serves_what_the_kit_serves(checkpoints, tmp_path):
    from gift.runner import PolicyRunner
    rng = np.random.default_rng(0)
    cases, served = {}, {}
    for (recipe, variant), ck in checkpoints.items():
        runner = PolicyRunner(ck, synchronous=True)
        h, w = runner.image_shape[1:]
        obs, got = [], []
        for _ in range(3):
            runner.reset()
            runner.last_flex = rng.uniform(0.0, 0.8, 5).astype(np.float32)          # fed back from an earlier step
            image = rng.integers(0, 256, (h, w, 3), dtype=np.uint8)
            force = rng.uniform(0.0, 2.5, 5)
            force[0] = 0.01                                     # a silent thumb: the robot's estimate, passed as it is
            o = runner.observation(image, force)
            obs.append(dict(image=o["observation.images.head"].tolist(), state=o["observation.state"].tolist()))
            flex = runner.step(image, force)
            got.append(np.concatenate([flex, runner.predicted_force]) if runner.predicts_force else flex)
        runner.close()
        cases[f"{recipe}/{variant}"] = dict(checkpoint=str(ck), observations=obs)
        served[f"{recipe}/{variant}"] = np.array(got)
    (tmp_path / "cases.json").write_text(json.dumps(cases))
    r = subprocess.run([sys.executable, "-c", PLAIN, str(tmp_path / "cases.json")], capture_output=True, text=True, timeout=600)
    assert r.returncode == 0, r.stderr[-3000:]
    plain = json.loads(r.stdout.strip().splitlines()[-1])
    assert set(plain["gift_modules"]) <= {"gift", "gift.spec", "gift.lerobot", "gift.lerobot.steps"}, plain["gift_modules"]
    assert len(served) == 8
    for name, kit in served.items():
        np.testing.assert_allclose(np.array(plain["actions"][name]), kit, atol=1e-5, err_msg=name)

def test_each_recipe_is_in_its_checkpoints_pipelines(checkpoints):
    "The saved pipelines hold the recipe: the force input step with its parameters, LeRobot's relative pair enabled as trained."
    for (recipe, variant), ck in checkpoints.items():
        steps = json.loads((ck / "policy_preprocessor.json").read_text())["steps"]
        names = [s["registry_name"] for s in steps]
        assert names == ["rename_observations_processor", "to_batch_processor", "gift_force_input", "relative_actions_processor",
                         "device_processor", "normalizer_processor"], names
        assert steps[3]["config"]["enabled"] is (recipe == "cpu")
        assert steps[2]["config"]["baseline_shift"] and steps[2]["config"]["pinch_imputation"]
        post = json.loads((ck / "policy_postprocessor.json").read_text())["steps"]
        assert [s["registry_name"] for s in post] == ["unnormalizer_processor", "absolute_actions_processor", "device_processor"]
