"""Where a training step's time goes, for the CPU configuration: loading (and augmenting) the batch, the kit's
preprocessing (LeRobot's normalizer), the vision backbone's forward pass alone, the whole forward pass, the backward
pass, and the clip + optimizer step. Today's step (`--backbone train`: the ResNet trained, every image through it)
and the kit's CPU recipe (`--backbone frozen`: its features cached) on the same dataset, one after the other.
A profile, not a benchmark: no reference, no target (bench_train_recipe.py times the two recipes interleaved).
Run: .venv/bin/python benchmarks/profile_train_step.py [--steps N] [--sessions S]
"""

import argparse, dataclasses, os, tempfile, time
from pathlib import Path

os.environ.setdefault("HF_HUB_OFFLINE", "1")
PARTS = ("load", "preprocess", "backbone forward", "forward", "backward", "clip + optimizer")


def profile(cfg, out: Path, steps: int, warmup: int = 3) -> dict:
    "Mean milliseconds per step of each part, over `steps` steps after `warmup`."
    import torch
    from accelerate import Accelerator
    from gift.features import features_as_images
    from gift.training import next_batches, open_run
    acc = Accelerator(cpu=True)
    run = open_run(cfg, out, acc)
    pol, t = run.policy, dict.fromkeys(PARTS, 0.0)

    def timed(part, f):
        t0 = time.perf_counter()
        r = f()
        t[part] += time.perf_counter() - t0
        return r

    cams = run.tset.meta.camera_keys
    for k in range(warmup + steps):
        if k == warmup: t = dict.fromkeys(PARTS, 0.0)
        [(_, batch)] = timed("load", lambda: next_batches([run]))
        b = dict(batch)
        feats = b.pop("image_features", None)
        b = timed("preprocess", lambda: run.pre(b))
        with torch.no_grad():
            if feats is not None: timed("backbone forward", lambda: None)
            else: timed("backbone forward", lambda: [pol.model.backbone(b[c]) for c in cams])
        if feats is not None:
            b.update(feats)
            with features_as_images(pol): loss, _ = timed("forward", lambda: pol.forward(b))
        else: loss, _ = timed("forward", lambda: pol.forward(b))
        timed("backward", loss.backward)

        def step():
            torch.nn.utils.clip_grad_norm_(pol.parameters(), cfg.grad_clip_norm)
            run.opt.step()
            run.opt.zero_grad()
        timed("clip + optimizer", step)
    return {p: 1000 * v / steps for p, v in t.items()}


def main(argv=None):
    ap = argparse.ArgumentParser()
    ap.add_argument("--steps", type=int, default=30)
    ap.add_argument("--sessions", type=int, default=3)
    a = ap.parse_args(argv)
    import torch
    from gift.train_config import TrainConfig
    from gift.testing import tiny_dataset
    d = Path(tempfile.mkdtemp(prefix="gift-profile-"))
    root = tiny_dataset(d, sessions=a.sessions, seconds=6.0)
    base = TrainConfig.small(dataset_root=str(root), steps=10**6, save_every=10**9)
    rows = {name: profile(dataclasses.replace(base, **kw), d / name, a.steps)
            for name, kw in (("today's step (backbone trained)", dict(backbone="train", feature_cache=False)),
                             ("CPU recipe (frozen, cached)", {}))}
    print(f"ms per step, {a.steps} steps after 3 of warm-up, {torch.get_num_threads()} threads, batch {base.batch_size}")
    print("| part | " + " | ".join(rows) + " |")
    print("|---|" + "---|" * len(rows))
    for p in PARTS + ("total",):
        vals = [sum(r.values()) if p == "total" else r[p] for r in rows.values()]
        print(f"| {p} | " + " | ".join(f"{v:.1f}" for v in vals) + " |")
    return rows


if __name__ == "__main__":
    main()
