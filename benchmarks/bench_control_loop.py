"""Per-step overhead of the rollout control loop: the kit's own work (observation, force estimate, retargeting,
lift rule, logging), with the driver I/O (hand read and command through TetherIA's SDK, arm command through
LeRobot's bus, over ptys to the emulators) timed beside it. Policy inference is not in it (bench_runner).

Reference: the 33 ms budget of a 30 Hz step. Target: kit work p99 < 2 ms.
--load K: K busy processes beside the loop (the machine under load); --realtime: the measured loop under SCHED_FIFO
(gift.runner.realtime_priority, what `gift rollout run --realtime` asks for), where the system permits it.
Run: .venv/bin/python benchmarks/bench_control_loop.py [--quick] [--load K] [--realtime] [--json OUT]
"""
import argparse, json, os, subprocess, sys, tempfile, time
os.environ.setdefault("HF_HUB_OFFLINE", "1")
import numpy as np
from bench_adapters import synthetic_estimator                                # the same synthetic calibration (a script beside this one)

def main(argv=None):
    ap = argparse.ArgumentParser()
    ap.add_argument("--quick", action="store_true")
    ap.add_argument("--load", type=int, default=0, help="busy processes beside the loop")
    ap.add_argument("--realtime", action="store_true", help="the measured loop under SCHED_FIFO")
    ap.add_argument("--json")
    a = ap.parse_args(argv)
    n = 120 if a.quick else 3000
    import torch
    from gift.sim.lab import Lab
    from gift.hand import HandDriver
    from gift.arm import ArmDriver, TrajectoryPlayer
    from gift.retarget import Retargeter, default_anchors
    from gift.rollout_log import RolloutLogWriter
    from gift.rig import LiftTrigger
    from gift.protocol import Protocol
    from gift.runner import realtime_priority
    rt, est, p = Retargeter(default_anchors()), synthetic_estimator(), Protocol()
    imu = np.array([0.0, -12.0, 0.0], np.float32)
    def observation(image, last, force):                                         # what PolicyRunner.observation builds
        state = np.concatenate([last, np.asarray(force, np.float32), imu]).astype(np.float32)
        img = torch.from_numpy(np.ascontiguousarray(image)).permute(2, 0, 1).float() / 255.0
        return {"observation.images.head": img, "observation.state": torch.from_numpy(state)}
    kit, io = [], []
    with Lab(seed=0, camera_size=(96, 128)) as lab, HandDriver(lab.ports["hand"]) as hand, ArmDriver(lab.ports["arm"]) as arm:
        lab.world.new_trial()
        w = RolloutLogWriter(tempfile.mkdtemp(prefix="gift-bench-loop-"), 1, "bench", "with_force")
        player, lift, last = TrajectoryPlayer(lab.trajectory), LiftTrigger(p), np.zeros(5, np.float32)
        frame = lab.camera.frames_until(0.0)[-1]
        burners = [subprocess.Popen([sys.executable, "-c", "while True: pass"]) for _ in range(a.load)]
        try:
            with realtime_priority(a.realtime) as granted:
                for k in range(n):
                    t0 = time.perf_counter(); r = hand.read(); t1 = time.perf_counter()
                    force, _ = est.update(r.position_deg, r.current_ma)
                    obs = observation(frame.image, last, force)
                    action = 0.5 + 0.3 * np.sin(np.full(5, k / 30.0))                      # the policy's place in the step
                    cmd = rt.decode(action.tolist()); last = action.astype(np.float32)
                    goal, phase = player.tick(lift.update(player.phase, force))
                    t2 = time.perf_counter(); hand.command(cmd); arm.move(goal); t3 = time.perf_counter()
                    w.step(k / 30.0, phase, action, cmd, r.position_deg, r.current_ma, force, frame_t=frame.t, frame_age=0.01)
                    t4 = time.perf_counter()
                    kit.append((t2 - t1) + (t4 - t3)); io.append((t1 - t0) + (t3 - t2))
                    if player.done: player = TrajectoryPlayer(lab.trajectory)
                    lab.advance(1 / 30)
        finally:
            for b in burners: b.kill()
        w.close()
    kit_ms, io_ms = np.array(kit) * 1000, np.array(io) * 1000
    row = dict(figure="control-loop overhead per step (ms)", kit_p50_ms=float(np.percentile(kit_ms, 50)), kit_p99_ms=float(np.percentile(kit_ms, 99)),
               io_p50_ms=float(np.percentile(io_ms, 50)), io_p99_ms=float(np.percentile(io_ms, 99)), budget_ms=1000 / 30, steps=n,
               target="kit work p99 < 2 ms", met=bool(np.percentile(kit_ms, 99) < 2.0))
    how = (f", {a.load} busy processes beside it" if a.load else "") + (
        (", SCHED_FIFO" if granted else ", SCHED_FIFO refused: normal priority") if a.realtime else "")
    row.update(load=a.load, realtime_asked=a.realtime, realtime=granted)
    row["table"] = dict(figure=f"control-loop overhead per step, kit's own work (driver I/O beside it){how}",
                        ours=f"p50 {row['kit_p50_ms']:.2f} ms, p99 {row['kit_p99_ms']:.2f} ms (I/O p50 {row['io_p50_ms']:.1f}, p99 {row['io_p99_ms']:.1f} ms)",
                        reference="33.3 ms budget at 30 Hz", ratio=row["kit_p99_ms"] / (1000 / 30), target="p99 < 2 ms", met=row["met"])
    print(f"control loop{how}, {n} steps: kit work p50 {row['kit_p50_ms']:.2f} ms, p99 {row['kit_p99_ms']:.2f} ms; driver I/O p50 {row['io_p50_ms']:.1f} ms, "
          f"p99 {row['io_p99_ms']:.1f} ms; budget 33.3 ms; target p99 < 2 ms: {'met' if row['met'] else 'NOT met'}")
    if a.json: open(a.json, "w").write(json.dumps(row, indent=1))
    return row

if __name__ == "__main__": main()
