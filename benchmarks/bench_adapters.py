"""Per-step cost of the two robot adapters: retargeting decode + force estimate (target p99 < 50 us).

Reference in the same run: one scipy PchipInterpolator call on a scalar, timed in blocks interleaved with ours
(gift.bench.interleaved: 5 pairs of blocks; the p99 is each block's, the figures the pairs' medians).
Run: .venv/bin/python benchmarks/bench_adapters.py [--quick] [--json OUT]
"""

import argparse, json, time
import numpy as np
from scipy.interpolate import PchipInterpolator
from gift.retarget import Retargeter, default_anchors
from gift.force import Baseline, NewtonCal, ForceEstimator


def synthetic_estimator():
    bins = [list(np.linspace(0, 250, 16))] * 7
    bl = Baseline(
        ["directional"] * 7,
        [[100.0, 3.0]] * 7,
        bins,
        [list(100 + 3 * np.array(b) + 60) for b in bins],
        [list(100 + 3 * np.array(b) - 60) for b in bins],
        {},
    )
    nc = NewtonCal([1 / 250] * 5, [0.0] * 5, [60.0] * 5, [1.0] * 5, [[0, 5]] * 5, 5.0)
    return ForceEstimator(bl, nc, [2000.0] * 7)


def timeit(fn, n):
    ts = np.empty(n)
    for k in range(n):
        t = time.perf_counter_ns()
        fn(k)
        ts[k] = time.perf_counter_ns() - t
    return ts / 1000.0


def main(argv=None):
    ap = argparse.ArgumentParser()
    ap.add_argument("--quick", action="store_true")
    ap.add_argument("--json")
    a = ap.parse_args(argv)
    n = 5_000 if a.quick else 50_000
    rt, est = Retargeter(default_anchors()), synthetic_estimator()
    flex = np.random.default_rng(0).uniform(0, 1, (n, 5)).tolist()
    pos = np.random.default_rng(1).uniform(0, 250, (n, 7))
    cur = 100 + 3 * pos + np.random.default_rng(2).normal(0, 20, (n, 7))
    x = np.linspace(0, 1, 5)
    p = PchipInterpolator(x, x**2)
    from gift.bench import interleaved, verdict

    pairs, p50 = 5, {"ours": [], "reference": []}

    def block(fn, who):
        ts = timeit(fn, n // pairs)
        p50[who].append(float(np.percentile(ts, 50)))
        return float(np.percentile(ts, 99))

    res = interleaved(
        lambda: block(lambda k: (rt.decode(flex[k]), est.update(pos[k], cur[k])), "ours"),
        lambda: block(lambda k: p(flex[k][0]), "reference"),
        pairs=pairs,
        ratio=lambda o, r: o / r,
    )
    row = dict(
        figure="retargeting + estimator per step (us)",
        ours_p50=float(np.median(p50["ours"])),
        ours_p99=res["ours"],
        reference="one PchipInterpolator call (us)",
        reference_p50=float(np.median(p50["reference"])),
        reference_p99=res["reference"],
        ratio_p99=res["ratio"],
        spread=res["spread"],
        pairs=pairs,
        target="p99 < 50 us",
        met=verdict(res["ours_each"], lambda v: v < 50),
    )
    row["table"] = dict(
        figure="retargeting + force estimate per step",
        ours=f"p50 {row['ours_p50']:.0f} us, p99 {row['ours_p99']:.0f} us",
        reference=f"one PchipInterpolator call: p99 {row['reference_p99']:.0f} us",
        ratio=row["ratio_p99"],
        spread=res["spread"],
        target="p99 < 50 us",
        met=row["met"],
    )
    print(
        f"adapters per step: p50 {row['ours_p50']:.1f} us, p99 {row['ours_p99']:.1f} us; one PCHIP call p50 {row['reference_p50']:.1f} us, "
        f"p99 {row['reference_p99']:.1f} us; ratio pairs {res['spread'][0]:.2f}-{res['spread'][1]:.2f}; target p99 < 50 us: {row['met']}"
    )
    if a.json:
        open(a.json, "w").write(json.dumps(row, indent=1))
    return row


if __name__ == "__main__":
    main()
