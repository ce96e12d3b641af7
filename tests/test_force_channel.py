"The force channel from the command line: the probe of a checkpoint, the constant dims in `gift train compare`."
import json
from conftest import run_gift

def test_probe_cli_without_force_is_exactly_zero(tiny_kit, tmp_path):
    out = tmp_path / "probe.json"
    r = run_gift("train", "probe", tiny_kit["checkpoints"]["without_force"], "--dataset", tiny_kit["dir"] / "ds", "--frames", "8", "--json", out)
    assert "without_force: +0.0000 flex/N" in r.stdout and "exactly 0" in r.stdout, r.stdout
    res = json.loads(out.read_text())
    assert res["reliance"] == [0.0, 0.0, 0.0] and res["frames"] == 8
    assert all(v == [0.0, 0.0, 0.0] for p in res["probes"].values() for v in p["slope_flex_per_n"].values())

def test_probe_cli_with_force_and_refusals(tiny_kit, tmp_path):
    r = run_gift("train", "probe", tiny_kit["checkpoints"]["with_force"], "--dataset", tiny_kit["dir"] / "ds", "--frames", "8")
    assert "\nwith_force: " in "\n" + r.stdout and "grip pair force input" in r.stdout, r.stdout
    bad = run_gift("train", "probe", tmp_path, "--dataset", tiny_kit["dir"] / "ds", check=False)
    assert bad.returncode == 2 and "not a policy checkpoint" in bad.stderr and "Fix:" in bad.stderr, bad.stderr

def test_compare_names_the_constant_dims(tiny_kit):
    ck = tiny_kit["checkpoints"]
    r = run_gift("train", "compare", ck["with_force"], ck["without_force"])
    assert "constant in training, masked in both: force_middle_n" in r.stdout, r.stdout

def test_register_refuses_a_crafted_checkpoint(tiny_kit, tmp_path):
    "A checkpoint whose processor JSON names an arbitrary class is refused at registration, and nothing of it runs."
    import shutil
    bad = tmp_path / "crafted"
    shutil.copytree(tiny_kit["checkpoints"]["with_force"], bad)
    marker = tmp_path / "created-by-checkpoint"
    pj = bad / "pretrained_model" / "policy_preprocessor.json"
    d = json.loads(pj.read_text())
    d["steps"].insert(0, {"class": "subprocess.Popen", "config": {"args": ["touch", str(marker)]}})
    pj.write_text(json.dumps(d))
    kit = dict(tiny_kit, checkpoints=dict(tiny_kit["checkpoints"], with_force=bad))
    from conftest import register_args
    r = run_gift(*register_args(kit, tmp_path / "protocol.json", "rollouts_per_policy=1"), check=False)
    assert r.returncode == 2 and "a step may name only a registered processor" in r.stderr and len(r.stderr.strip().splitlines()) == 1, r.stderr
    assert not marker.exists() and not (tmp_path / "protocol.json").exists()
