"""Training cost of the demo's CPU configuration as the demo pays it: the three variants trained together for N steps
each (startup, the frozen backbone's feature computation and the checkpoints included), the kit's CPU recipe
(`TrainConfig.small()`: backbone frozen, features cached) against today's step kept as the reference
(`TrainConfig.small(backbone="train", feature_cache=False)`: the ResNet trained, every image through it). Each run in
a fresh process (no cache carried over), ours and the reference interleaved; the ratio is the median of the pairs'
(reference time / ours), with its spread; target >= 3. Default: 4 demonstrations of 9 s at 48 x 64 (the demo's
sessions, a third of its 12) and N=267 steps a variant (a third of its 800): the demo's steps per frame, so the
one-off per-frame feature computation weighs as much as in the demo (at N=100 it weighs 2.7 times as much: ratio
2.6-2.7 there on 2026-12-20); 3 pairs. --quick: one 3 s session, N=2, 1 pair (a smoke run, not a verdict).
Run: .venv/bin/python benchmarks/bench_train_recipe.py [--quick] [--steps N] [--pairs P] [--json OUT]
"""

import argparse, json, os, subprocess, sys, tempfile
from pathlib import Path

os.environ.setdefault("HF_HUB_OFFLINE", "1")

CHILD = """
import json, sys, time
from pathlib import Path
from gift.spec import VARIANTS
from gift.train_config import TrainConfig
from gift.training import train_together
root, out, steps, kw = sys.argv[1], Path(sys.argv[2]), int(sys.argv[3]), json.loads(sys.argv[4])
cfg = TrainConfig.small(dataset_root=root, steps=steps, save_every=max(1, steps // 4), **kw)
t = time.perf_counter()
res = train_together([cfg.with_variant(v) for v in VARIANTS], [out / v for v in VARIANTS], progress=False)
print(json.dumps(dict(seconds=time.perf_counter() - t, last=[r["losses"][-1]["loss"] for r in res])))
"""


def train_seconds(root: Path, out: Path, steps: int, **kw) -> float:
    "Wall time of the three variants' training in a fresh process (imports excluded)."
    r = subprocess.run([sys.executable, "-c", CHILD, str(root), str(out), str(steps), json.dumps(kw)],
                       capture_output=True, text=True, check=True)
    return json.loads(r.stdout.strip().splitlines()[-1])["seconds"]


def main(argv=None):
    ap = argparse.ArgumentParser()
    ap.add_argument("--quick", action="store_true")
    ap.add_argument("--steps", type=int, default=267, help="N: steps per variant (default: the demo's steps per frame)")
    ap.add_argument("--pairs", type=int, default=3)
    ap.add_argument("--json")
    a = ap.parse_args(argv)
    n, pairs = (2, 1) if a.quick else (a.steps, a.pairs)
    from gift.testing import tiny_dataset
    from gift.bench import interleaved, interleaved_row, verdict

    d = Path(tempfile.mkdtemp(prefix="gift-bench-recipe-"))
    root = tiny_dataset(d, sessions=1, seconds=3.0) if a.quick else tiny_dataset(d, sessions=4, seconds=9.0)
    k = iter(range(10**6))
    res = interleaved(lambda: train_seconds(root, d / f"ours{next(k)}", n),
                      lambda: train_seconds(root, d / f"ref{next(k)}", n, backbone="train", feature_cache=False),
                      pairs=pairs)
    row = interleaved_row(f"training the three variants, CPU configuration, {n} steps each (s)", res,
                          "ratio (today's time / ours) >= 3", verdict(res["ratio_each"], lambda q: q >= 3),
                          reference_name="today's step: the backbone trained, no feature cache", steps=n)
    print(f"three variants x {n} steps: ours {res['ours']:.1f} s, today's step {res['reference']:.1f} s; ratio "
          f"{res['ratio']:.2f} (pairs {res['spread'][0]:.2f}-{res['spread'][1]:.2f}; target 3: {row['met']})")
    if a.json:
        open(a.json, "w").write(json.dumps(row, indent=1))
    return row


if __name__ == "__main__":
    main()
