"""Dataset build throughput: `build_dataset` (read sessions, decode video, calibrate, resample, write through LeRobot)
against LeRobot's own create/add_frame/save_episode on the same frames (target ratio >= 0.95, frames/s ours / reference).
The two builds are interleaved (gift.bench.interleaved, 5 pairs; --quick 1): the ratio is the pairs' median, with its spread.

Default: 6 emulated sessions of 10 s; --paper: 73 sessions, 38,150 frames (the paper's corpus; long); --quick: 2 x 3 s, 1 pair.
Run: .venv/bin/python benchmarks/bench_dataset_build.py [--quick|--paper] [--pairs P] [--json OUT]
"""

import argparse, json, os, shutil, tempfile, time
from pathlib import Path

os.environ.setdefault("HF_HUB_OFFLINE", "1")


def main(argv=None):
    ap = argparse.ArgumentParser()
    ap.add_argument("--quick", action="store_true")
    ap.add_argument("--paper", action="store_true")
    ap.add_argument("--pairs", type=int, help="interleaved pairs (default 5; --quick 1)")
    ap.add_argument("--json")
    a = ap.parse_args(argv)
    n, secs = (2, 3.0) if a.quick else (73, 38150 / 73 / 30 + 0.05) if a.paper else (6, 10.0)
    from gift.sim.operator import capture_emulated
    from gift.capture import load_session, session_images
    from gift.dataset import (
        build_dataset,
        episode_arrays,
        session_calibration,
        dataset_features,
        video_encoder,
        IMAGE_KEY,
        TASK,
    )
    from gift.sim.operator import calibrate_glove_emulated
    from lerobot.datasets.lerobot_dataset import LeRobotDataset

    d = Path(tempfile.mkdtemp(prefix="gift-bench-ds-"))
    cal = calibrate_glove_emulated(d / "glove.json", seed=0)
    sessions = [capture_emulated(d / f"s{k:03d}", seed=k, seconds=secs, calibration_path=cal) for k in range(n)]
    eps = []
    for s_dir in sessions:
        s = load_session(s_dir)
        imgs = session_images(s)
        eps.append(episode_arrays(s, imgs, session_calibration(s)))
    k, reps = [0], []

    def ours():
        k[0] += 1
        t = time.perf_counter()
        reps.append(build_dataset(sessions, d / f"ours{k[0]}", progress=False))
        dt = time.perf_counter() - t
        shutil.rmtree(d / f"ours{k[0]}", ignore_errors=True)
        return dt

    def reference():
        k[0] += 1
        t = time.perf_counter()
        ds = LeRobotDataset.create(
            "local/ref",
            30,
            dataset_features(eps[0]["images"].shape[1:]),
            root=d / f"ref{k[0]}",
            use_videos=True,
            video_backend="pyav",
            image_writer_threads=2,
            rgb_encoder=video_encoder(),
        )
        for ep in eps:
            for st, ac, im in zip(ep["state"], ep["action"], ep["images"]):
                ds.add_frame({IMAGE_KEY: im, "observation.state": st, "action": ac, "task": TASK})
            ds.save_episode()
        ds.finalize()
        dt = time.perf_counter() - t
        shutil.rmtree(d / f"ref{k[0]}", ignore_errors=True)
        return dt

    from gift.bench import interleaved, interleaved_row, verdict

    res = interleaved(ours, reference, pairs=a.pairs or (1 if a.quick else 5))  # ratio: t_ref / t_ours = ours' frames/s over theirs
    frames = reps[0]["frames"]
    row = interleaved_row("dataset build, frames/s", res, "ratio >= 0.95", verdict(res["ratio_each"], lambda q: q >= 0.95),
                          reference_name="LeRobot add_frame/save_episode on the same frames", frames=frames, sessions=n)
    row["ours"], row["reference"] = frames / res["ours"], frames / res["reference"]    # build times as frames/s
    print(
        f"{n} sessions, {frames} frames: ours {row['ours']:.0f} frames/s, LeRobot alone {row['reference']:.0f} frames/s, ratio {row['ratio']:.2f} "
        f"(pairs {res['spread'][0]:.2f}-{res['spread'][1]:.2f}; target 0.95: {row['met']})"
    )
    shutil.rmtree(d, ignore_errors=True)
    if a.json:
        open(a.json, "w").write(json.dumps(row, indent=1))
    return row


if __name__ == "__main__":
    main()
