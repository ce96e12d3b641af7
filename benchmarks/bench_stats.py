"""`gift stats` on 10,000 rollout logs against pandas reading the same files (target ratio >= 0.5, i.e. the whole
analysis takes at most twice as long as pandas just reading the JSON lines).

Run: .venv/bin/python benchmarks/bench_stats.py [--quick] [--n N] [--json OUT]
"""
import argparse, json, os, tempfile, time
from pathlib import Path
import numpy as np

def _write(args):
    from gift.stats import write_synthetic_log
    d, k = args; pol = ("with_force", "without_force")[k % 2]
    hold = float(np.random.default_rng(k).normal(1.2 if pol == "with_force" else 2.5, 0.3))
    write_synthetic_log(d, k, "S1", pol, hold_n=hold, seconds=(0.5, 1.0, 0.5, 1.0), seed=k)

def main(argv=None):
    ap = argparse.ArgumentParser(); ap.add_argument("--quick", action="store_true"); ap.add_argument("--n", type=int); ap.add_argument("--json")
    a = ap.parse_args(argv)
    n = a.n or (60 if a.quick else 10_000)
    import pandas as pd
    from gift.stats import write_synthetic_log
    from gift.analysis import analyse_input
    d = Path(tempfile.mkdtemp(prefix="gift-bench-stats-"))
    from concurrent.futures import ProcessPoolExecutor
    with ProcessPoolExecutor(os.cpu_count() or 1) as pool:                        # writing the corpus is not what is measured
        list(pool.map(_write, [(d, k) for k in range(1, n + 1)], chunksize=200))
    files = sorted(d.glob("rollout-*.jsonl"))
    t = time.perf_counter(); rep = analyse_input(d, count_unverified=True); ours = time.perf_counter() - t   # synthetic logs carry no session key
    t = time.perf_counter()
    for f in files: pd.read_json(f, lines=True)
    ref = time.perf_counter() - t
    assert len(rep["rollouts"]) == n
    ratio = ref / ours
    row = dict(figure=f"gift stats on {n} rollout logs (s)", ours_s=ours, reference_s=ref, ratio=ratio, logs=n, steps_per_log=90,
               target="ratio >= 0.5", met=bool(ratio >= 0.5))
    row["table"] = dict(figure=f"`gift stats` on {n:,} rollout logs", ours=f"{ours:.1f} s", reference=f"pandas read_json(lines) of the same files: {ref:.1f} s",
                        ratio=ratio, target="ratio >= 0.5", met=row["met"])
    print(f"stats on {n} logs: {ours:.2f} s; pandas reading them: {ref:.2f} s; ratio {ratio:.2f} (target >= 0.5): {'met' if row['met'] else 'NOT met'}")
    if a.json: open(a.json, "w").write(json.dumps(row, indent=1))
    return row

if __name__ == "__main__": main()
