"""Training step time: the kit's `train` against LeRobot's own trainer (lerobot_train.train) on the same data and
ACT config (target: ours/theirs steps per second >= 0.95). Startup is cancelled by timing N and 2N steps.
Ours and theirs are measured interleaved (gift.bench.interleaved): the ratio is the median of the pairs', with its
spread. Default: the CPU configuration, N=20, 5 pairs; --quick: N=2, 1 pair (a smoke run, not a verdict).
--steps N --pairs P: a longer run (the suite's second row, N=100, 3 pairs: the frame cache amortised; target >= 1.0).
Run: .venv/bin/python benchmarks/bench_train_step.py [--quick] [--steps N] [--pairs P] [--json OUT]
"""

import argparse, json, os, tempfile, time
from pathlib import Path

os.environ.setdefault("HF_HUB_OFFLINE", "1")


def main(argv=None):
    ap = argparse.ArgumentParser()
    ap.add_argument("--quick", action="store_true")
    ap.add_argument("--steps", type=int, default=20, help="N: the step time is (time(2N) - time(N)) / N")
    ap.add_argument("--pairs", type=int, default=5)
    ap.add_argument("--json")
    a = ap.parse_args(argv)
    n, pairs = (2, 1) if a.quick else (a.steps, a.pairs)
    goal = 0.95 if n <= 20 else 1.0                            # #20: >= 0.95 at 20 steps, >= 1.0 over a longer run
    from gift.sim.operator import capture_emulated
    from gift.dataset import build_dataset
    from gift.sim.operator import calibrate_glove_emulated
    from gift.policy import act_config
    from gift.train_config import TrainConfig
    from gift.training import train, TrainingSet
    from lerobot.configs.default import DatasetConfig
    from lerobot.configs.train import TrainPipelineConfig
    from lerobot.scripts.lerobot_train import train as lr_train

    d = Path(tempfile.mkdtemp(prefix="gift-bench-train-"))
    cal = calibrate_glove_emulated(d / "glove.json", seed=0)
    build_dataset(
        [capture_emulated(d / f"s{k}", seed=k, seconds=4.0, calibration_path=cal) for k in range(2)],
        d / "ds",
        progress=False,
    )
    # the configuration LeRobot's trainer can run too: the backbone trained, every image through it
    base = TrainConfig.small(dataset_root=str(d / "ds"), image_augmentation=False, save_every=10**9, backbone="train",
                             feature_cache=False)

    def ours(steps):
        t = time.perf_counter()
        train(TrainConfig(**{**base.__dict__, "steps": steps}), d / f"ours{steps}", progress=False)
        return time.perf_counter() - t

    def theirs(steps):
        pol = act_config(base, TrainingSet(base, augment=False).meta)
        cfg = TrainPipelineConfig(
            dataset=DatasetConfig(
                repo_id=base.repo_id, root=base.dataset_root, video_backend="pyav", use_imagenet_stats=False
            ),
            policy=pol,
            output_dir=d / f"lr{steps}",
            steps=steps,
            batch_size=base.batch_size,
            num_workers=0,
            log_freq=10**9,
            save_checkpoint=False,
            seed=base.seed,
        )
        t = time.perf_counter()
        lr_train(cfg)
        return time.perf_counter() - t

    from gift.bench import interleaved, interleaved_row, verdict

    res = interleaved(lambda: (ours(2 * n) - ours(n)) / n, lambda: (theirs(2 * n) - theirs(n)) / n, pairs=pairs)
    o, r = res["ours"], res["reference"]
    row = interleaved_row(
        f"training step time (s), CPU configuration, {n} steps",
        res,
        f"ratio (theirs/ours time) >= {goal}",
        verdict(res["ratio_each"], lambda q: q >= goal),
        reference_name="LeRobot's own trainer, same data and config",
        steps=n,
    )
    print(
        f"step time over {n} steps: ours {o * 1000:.0f} ms, LeRobot's trainer {r * 1000:.0f} ms; ratio {res['ratio']:.2f} "
        f"(pairs {res['spread'][0]:.2f}-{res['spread'][1]:.2f}; target {goal}: {row['met']})"
    )
    if a.json:
        open(a.json, "w").write(json.dumps(row, indent=1))
    return row


if __name__ == "__main__":
    main()
