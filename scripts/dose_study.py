"""Dose and budget: the with-force policy's force reliance against the number of demonstrations and training steps.

Reads a finished `gift demo` run folder (its sessions, glove calibration and held-out probe dataset), builds a
dataset from the first K sessions, trains the with-force variant with the demo's settings for N steps, and probes
it on the run's held-out probe dataset. Prints one Markdown table row per (K, N) and writes them as JSON.

    .venv/bin/python scripts/dose_study.py RUN_FOLDER --sessions 6 12 --steps 400 800 1600 --out dose.json
"""
import argparse, dataclasses, json, sys, time
from pathlib import Path


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("run", type=Path, help="a finished gift demo folder")
    ap.add_argument("--sessions", type=int, nargs="+", default=[6, 12])
    ap.add_argument("--steps", type=int, nargs="+", default=[400, 800])
    ap.add_argument("--out", type=Path, default=None)
    args = ap.parse_args(argv)
    from gift.dataset import build_dataset
    from gift.demo_config import DemoConfig
    from gift.training import train
    from gift.policy import force_input_step
    from gift.probe import force_probe, probe_frames
    cfg = DemoConfig(**{k: tuple(v) if isinstance(v, list) else v for k, v in json.loads((args.run / "demo_config.json").read_text()).items()})
    sessions = sorted((args.run / "sessions").glob("session-*"))
    work = args.run / "dose_study"
    rows = []
    frames = None
    print("| demonstrations | steps | reliance (flex/N) | 95 % CI | verdict | train s |")
    print("|---|---|---|---|---|---|")
    for k in args.sessions:
        ds = work / f"dataset-{k}"
        if not (ds / "meta" / "info.json").exists(): build_dataset(sessions[:k], ds, progress=False)
        for n in args.steps:
            base = cfg.train_config(str(ds))
            t = time.monotonic()
            folder = work / f"with_force-{k}-{n}"
            r = train(dataclasses.replace(base, steps=n, save_every=n), folder, resume=(folder / "checkpoints" / "last").exists(), progress=False)
            secs = time.monotonic() - t
            frames = frames or probe_frames(args.run / "probe_dataset", inputs=force_input_step(base))
            p = force_probe(r["checkpoint"], frames=frames)
            m, lo, hi = p["reliance"]
            rows.append(dict(sessions=k, steps=n, reliance=p["reliance"], verdict=p["verdict"], train_s=secs))
            print(f"| {k} | {n} | {m:+.4f} | {lo:+.4f} to {hi:+.4f} | {p['verdict']} | {secs:.0f} |", flush=True)
    if args.out: args.out.write_text(json.dumps(dict(run=str(args.run), world=cfg.world, rows=rows), indent=1) + "\n")
    return 0


if __name__ == "__main__":
    sys.exit(main())
