"""Capture on wall-clock time: the glove at 500 Hz and the head camera at 30 fps for 10 minutes.

Figures: glove samples and camera frames dropped (reference in the same run: what the emulators sent; target 0),
and the glove timestamp error against the emulator's truth (after removing the constant clock offset; reference:
one video frame, 33 ms; target p99 < 5 ms).
Run: .venv/bin/python benchmarks/bench_capture.py [--quick] [--seconds S] [--json OUT]
"""
import argparse, json, queue, tempfile, threading, time
from pathlib import Path
import numpy as np

def main(argv=None):
    ap = argparse.ArgumentParser(); ap.add_argument("--quick", action="store_true"); ap.add_argument("--seconds", type=float)
    ap.add_argument("--json"); a = ap.parse_args(argv)
    seconds = a.seconds or (4.0 if a.quick else 600.0)
    from gift.sim.glove_emulator import GloveEmulator, GraspCycle
    from gift.glove import GloveDriver
    from gift.sim.camera import Scene, SimCamera
    from gift.capture import CaptureSession, load_session
    emu = GloveEmulator(hand=GraspCycle(0), seed=0, rate_hz=500, realtime=True).start()
    drv = GloveDriver(emu.port).connect()
    cam = SimCamera(lambda: Scene(np.zeros(5), 0.5), size=(96, 128))
    q, stop, sent_frames = queue.Queue(), threading.Event(), [0]
    def grab():
        while not stop.is_set(): q.put(cam.read()); sent_frames[0] += 1
    th = threading.Thread(target=grab, daemon=True); th.start()
    def frames():
        out = []
        while True:
            try: out.append(q.get_nowait())
            except queue.Empty: return out
    folder = Path(tempfile.mkdtemp(prefix="gift-bench-capture-")) / "session"
    cs = CaptureSession(folder, drv, frames, operator="bench").start()
    seq0 = emu.seq
    cs.record(seconds)
    stop.set(); th.join(timeout=2)
    cs.stop(); seq1 = emu.seq
    drv.close(); emu.close()
    s = load_session(folder)
    seqs = s.glove["seq"]
    sent_glove = int(seqs.max() - seqs.min() + 1) if len(seqs) else 0                # every sample the emulator sent over the session's span
    dropped_glove = sent_glove - len(np.unique(seqs))
    dropped_frames = sent_frames[0] - len(s.frames["t"])
    truth = emu.truth().set_index("seq")["t_sim"]
    t_true = truth.loc[seqs].to_numpy()                                           # the emulator samples its hand at t_sim (its wall clock, from its start)
    def abs_err_ms(t):
        e = t - t_true; return np.abs(e - np.median(e)) * 1000                     # a constant offset between the two clocks is not an error
    err_ms, online_ms = abs_err_ms(s.glove["t_host"]), abs_err_ms(s.glove["t_host_online"])
    p99 = float(np.percentile(err_ms, 99))
    row = dict(figure="capture: dropped glove samples / camera frames; glove timestamp error p99", seconds=seconds,
               glove_sent=sent_glove, glove_dropped=int(dropped_glove), frames_sent=int(sent_frames[0]), frames_dropped=int(dropped_frames),
               timestamp_error_p99_ms=p99, timestamp_error_p50_ms=float(np.percentile(err_ms, 50)), reference_frame_ms=1000 / 30,
               online_map_error_p99_ms=float(np.percentile(online_ms, 99)), online_map_error_max_ms=float(online_ms.max()),
               target="0 dropped; p99 < 5 ms", met=bool(dropped_glove == 0 and dropped_frames <= 0 and p99 < 5.0),
               table=dict(figure=f"capture, {seconds:.0f} s at 500 Hz + 30 fps: dropped; timestamp error p99",
                          ours=f"{dropped_glove} samples, {max(dropped_frames, 0)} frames; {p99:.2f} ms",
                          reference=f"sent {sent_glove} samples, {sent_frames[0]} frames; one frame {1000 / 30:.1f} ms",
                          ratio=p99 / (1000 / 30), target="0 dropped, p99 < 5 ms"))
    row["table"]["met"] = row["met"]
    print(f"capture {seconds:.0f} s: glove {sent_glove} sent, {dropped_glove} dropped; frames {sent_frames[0]} sent, {dropped_frames} dropped; "
          f"timestamp error p50 {row['timestamp_error_p50_ms']:.3f} ms, p99 {p99:.3f} ms (the live map: p99 {row['online_map_error_p99_ms']:.2f} ms, "
          f"max {row['online_map_error_max_ms']:.2f} ms; one frame {1000/30:.1f} ms): {'met' if row['met'] else 'NOT met'}")
    if a.json: open(a.json, "w").write(json.dumps(row, indent=1))
    return row

if __name__ == "__main__": main()
