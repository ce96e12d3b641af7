"""Training scales out through accelerate: `accelerate launch` on 2 CPU processes (gloo), each with half the batch, gives
the policy one process gives with the whole batch (every process draws the same global batch and trains on its part;
accelerate averages the gradients), within floating-point tolerance."""
import json, os, subprocess, sys
from pathlib import Path

TRAIN = """
import sys
from gift.training import train
from gift.testing import tiny_config
root, out, batch = sys.argv[1], sys.argv[2], int(sys.argv[3])
# deterministic but for the batch split: no dropout, no CVAE sampling, and chunks of one action (no padded actions,
# whose share of a process's loss would differ between the two halves)
cfg = tiny_config(root, steps=4, save_every=4, batch_size=batch, dropout=0.0, use_vae=False, chunk_size=1,
                  n_action_steps=1)
r = train(cfg, out, progress=False)
import json, os
from pathlib import Path
# each process's own losses (its half of the batch)
Path(out).mkdir(parents=True, exist_ok=True)
Path(out, f"losses-{os.environ.get('RANK', '0')}.json").write_text(json.dumps([x["loss"] for x in r["losses"]]))
"""


def weights(run: Path) -> dict:
    from safetensors.torch import load_file
    return load_file(str(run / "checkpoints" / "last" / "pretrained_model" / "model.safetensors"))


def test_two_processes_train_as_one_with_the_same_global_batch(tmp_path):
    from gift.testing import tiny_dataset
    root = tiny_dataset(tmp_path, sessions=1, seconds=2.0)
    script = tmp_path / "train.py"
    script.write_text(TRAIN)
    env = dict(os.environ, OMP_NUM_THREADS="1")
    subprocess.run([sys.executable, str(script), str(root), str(tmp_path / "one"), "8"], check=True, env=env)
    # accelerate's torchrun launcher (named --multi_gpu; its --cpu launcher starts several processes only under MPI):
    # each process's Accelerator(cpu=True) then joins a gloo group
    launch = [sys.executable, "-m", "accelerate.commands.launch", "--multi_gpu", "--num_processes", "2",
              "--num_machines", "1", "--mixed_precision", "no", "--dynamo_backend", "no", "--main_process_port", "29517"]
    r = subprocess.run(launch + [str(script), str(root), str(tmp_path / "two"), "4"], env=env, capture_output=True,
                       text=True, timeout=600)
    assert r.returncode == 0, r.stderr[-3000:]
    one, two = weights(tmp_path / "one"), weights(tmp_path / "two")
    assert one.keys() == two.keys()
    floats = [k for k, v in one.items() if v.dtype.is_floating_point]
    worst = max(float((one[k] - two[k]).abs().max()) for k in floats)
    l1 = json.loads((tmp_path / "one" / "losses-0.json").read_text())
    l2 = [sum(x) / 2 for x in zip(*(json.loads((tmp_path / "two" / f"losses-{k}.json").read_text()) for k in (0, 1)))]
    # the global loss of each step (the two halves' mean) is the one process's, and so are the weights after four steps
    assert max(abs(a - b) for a, b in zip(l1, l2)) < 1e-5, (l1, l2)
    assert worst < 5e-5, worst
    # and the comparison can fail: a run with another global batch ends elsewhere
    subprocess.run([sys.executable, str(script), str(root), str(tmp_path / "other"), "4"], check=True, env=env)
    other = weights(tmp_path / "other")
    assert max(float((one[k] - other[k]).abs().max()) for k in floats) > 20 * max(worst, 1e-6)
