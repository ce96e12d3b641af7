"""Missed 30 Hz deadlines over a rollout with the paper-size ACT (dim 512, 4+1 layers, chunk 100) on this CPU.

Ours: PolicyRunner (chunks refilled early on a background thread). Reference in the same run: the naive loop, which
computes each chunk when the previous one runs out (what ACTPolicy.select_action does) and so stalls.
A step misses its deadline when it returns after its 33.3 ms slot. Default 2,000 steps (67 s per loop); --quick: 30.
Run: .venv/bin/python benchmarks/bench_runner.py [--quick] [--json OUT]
"""
import argparse, json, os, tempfile, time
from pathlib import Path
os.environ.setdefault("HF_HUB_OFFLINE", "1")
import numpy as np

def paper_checkpoint(d: Path):
    "A paper-size ACT checkpoint (untrained weights: the cost is the same) in the kit's format, on a 1-episode dataset."
    from gift.sim.operator import capture_emulated
    from gift.dataset import build_dataset
    from gift.sim.operator import calibrate_glove_emulated
    from gift.train_config import TrainConfig
    from gift.training import train
    cal = calibrate_glove_emulated(d / "glove.json", seed=0)
    build_dataset([capture_emulated(d / "s0", seed=0, seconds=4.0, calibration_path=cal)], d / "ds", progress=False)
    return train(TrainConfig(dataset_root=str(d / "ds"), steps=1, save_every=1, batch_size=2), d / "ckpt", progress=False)["checkpoint"]

def loop(step_fn, n, rate=30.0):
    missed, late, t0 = 0, [], time.monotonic()
    for k in range(n):
        step_fn(k)
        lag = time.monotonic() - (t0 + (k + 1) / rate)
        if lag > 0: missed += 1; late.append(lag * 1000)
        else: time.sleep(-lag)
    return missed, late

def main(argv=None):
    ap = argparse.ArgumentParser(); ap.add_argument("--quick", action="store_true"); ap.add_argument("--json"); a = ap.parse_args(argv)
    n = 30 if a.quick else 2000
    import torch
    from gift.runner import PolicyRunner
    d = Path(tempfile.mkdtemp(prefix="gift-bench-runner-"))
    ck = paper_checkpoint(d)
    img = np.zeros((96, 128, 3), np.uint8)
    r = PolicyRunner(ck); r.step(img, np.zeros(5))                         # the first chunk comes before the clock starts, as in a rollout
    ours, late_o = loop(lambda k: r.step(img, np.zeros(5)), n)
    infer = float(np.median(r.infer_ms)); r.close()
    naive = PolicyRunner(ck); naive.step(img, np.zeros(5)); queue = []
    def naive_step(k):
        nonlocal queue
        if not queue: queue = list(naive._predict(naive.observation(img, np.zeros(5)), 0)[1])
        queue.pop(0)
    ref, late_r = loop(naive_step, n); naive.close()
    row = dict(figure=f"missed 30 Hz deadlines over {n} steps, paper-size ACT, {torch.get_num_threads()} CPU threads", ours=ours, reference=ref,
               reference_name="naive loop that waits for each chunk", inference_ms_median=infer, target="0 missed", met=ours == 0)
    print(f"{n} steps at 30 Hz: ours missed {ours}, naive missed {ref} (chunk inference {infer:.0f} ms median); target 0: {'met' if ours == 0 else 'NOT met'}")
    if a.json: open(a.json, "w").write(json.dumps(row, indent=1))
    return row

if __name__ == "__main__": main()
