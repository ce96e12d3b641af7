"""Beyond the paper: the force-target policy under its grip loop (04f_grip_loop), on the emulated lab through the real
drivers: a registered session and its logs, the controller check of the session and the analysis, and the loop inside
every safety path (the force limit, the e-stop, a frozen estimate, a frozen servo, a pulled cable)."""
import json
from pathlib import Path
import numpy as np
import pytest
from conftest import run_gift, register_args
from test_faults import _reseal


def _loop(**kw):
    from gift.grip import GripLoop
    return GripLoop(**kw).as_dict()


def test_register_run_and_analyse_a_force_target_session(tiny_kit, tmp_path):
    kit = dict(tiny_kit, checkpoints=dict(tiny_kit["checkpoints"], force_target=tiny_kit["force_target"]))
    proto, logs = tmp_path / "eval" / "protocol.json", tmp_path / "eval" / "logs"
    sets = ("policy_a=force_target", "policy_b=with_force", "rollouts_per_policy=1", "vision_only_rollouts=0",
            "lift_timeout_s=1.0", "grip_loop=" + json.dumps(_loop()))
    r = run_gift(*register_args(kit, proto, *sets))
    assert "froze" in r.stdout, r.stdout
    assert json.loads(proto.read_text())["grip_loop"] == _loop()                       # frozen with the protocol's hash
    r = run_gift("rollout", "run", "--protocol", proto, "--logs", logs, "--emulated", "--seed", "3")
    assert "none (the protocol is complete)" in r.stdout, r.stdout
    from gift.rollout_log import read_rollout_log
    ft, wf = (read_rollout_log(logs / f"rollout-000{k}.jsonl") for k in (1, 2))
    assert (ft.policy, wf.policy) == ("force_target", "with_force")
    assert ft.header["grip_loop"] == _loop() and "grip_loop" not in wf.header
    assert ft.steps["force_pred"].shape == (ft.n_steps, 2) and ft.steps["flex_cmd"].shape == (ft.n_steps, 5)
    assert np.isfinite(ft.steps["force_pred"]).all() and "flex_cmd" not in wf.steps
    assert "grip_fault" in ft.end and "grip_fault" not in wf.end
    run_gift("stats", logs, "--protocol", proto, "--json", tmp_path / "report.json")
    rep = json.loads((tmp_path / "report.json").read_text())
    assert rep["grip_loop"] == _loop() and len(rep["rollouts"]) == 2

    # a log re-sealed with the session key under other gains: the analysis and the session refuse it by name
    from gift.protocol import read_session_key
    key = read_session_key(proto)
    edit = lambda rec: dict(rec, grip_loop=dict(rec["grip_loop"], ki=1.0)) if rec.get("kind") == "header" else rec
    _reseal(logs / "rollout-0001.jsonl", edit, key=key)
    bad = run_gift("stats", logs, "--protocol", proto, check=False)
    assert bad.returncode == 2 and "differs from the protocol's in ['ki']" in bad.stderr, bad.stderr
    assert "Traceback" not in bad.stderr and len(bad.stderr.strip().splitlines()) == 1, bad.stderr
    st = run_gift("rollout", "status", "--protocol", proto, "--logs", logs, check=False)
    assert st.returncode == 2 and "grip loop differs" in st.stderr, st.stderr
    drop = lambda rec: {k: v for k, v in rec.items() if k != "grip_loop"} if rec.get("kind") == "header" else rec
    _reseal(logs / "rollout-0001.jsonl", drop, key=key)
    bad = run_gift("stats", logs, "--protocol", proto, check=False)
    assert bad.returncode == 2 and "ran no grip loop" in bad.stderr, bad.stderr


def test_registration_refuses_a_loop_without_a_force_target_checkpoint(tiny_kit, tmp_path):
    sets = ("policy_a=with_force", "policy_b=without_force", "grip_loop=" + json.dumps(_loop(policy="with_force")))
    r = run_gift(*register_args(tiny_kit, tmp_path / "p.json", *sets), check=False)
    assert r.returncode == 2 and "does not predict force" in r.stderr, r.stderr
    sets = ("policy_a=with_force", "policy_b=without_force", "grip_loop=" + json.dumps(_loop(policy="vision_only")))
    r = run_gift(*register_args(tiny_kit, tmp_path / "q.json", *sets), check=False)
    assert r.returncode == 2 and "not a compared policy" in r.stderr, r.stderr
    assert not (tmp_path / "p.json").exists() and not (tmp_path / "q.json").exists()


class _Estimate:
    "The deployment estimator, with a fault from step `at` on: `add` newtons on the grip pair, or `freeze` it."
    def __init__(self, est, at, add=0.0, freeze=None):
        self.est, self.at, self.add, self.freeze, self.ceiling_n = est, at, add, freeze, est.ceiling_n
    def reset(self):
        self.k = 0
        self.est.reset()
    def update(self, pos, current):
        self.k += 1
        out = self.est.update(pos, current)
        self.newtons_n = np.array(self.est.newtons_n, float)
        if self.k >= self.at:
            if self.freeze is not None: self.newtons_n = np.array(self.freeze, float)
            self.newtons_n[:2] += self.add
        return out


@pytest.fixture
def grip_rig(tiny_kit, tmp_path):
    "A force-target rollout on the emulated lab, through the real drivers, its runner and the declared grip loop."
    from gift.arm import ArmDriver, load_trajectory
    from gift.force import load_force_calibration
    from gift.hand import HandDriver
    from gift.protocol import Protocol
    from gift.retarget import load_retarget
    from gift.rig import EStop, run_rollout
    from gift.rollout_log import RolloutLogWriter, read_rollout_log
    from gift.runner import PolicyRunner
    from gift.sim.lab import Lab, lab_rig
    p = Protocol(policy_a="force_target", policy_b="with_force", grip_loop=_loop(), lift_timeout_s=2.0)
    runner = PolicyRunner(tiny_kit["force_target"], synchronous=True)
    rt, traj = load_retarget(tiny_kit["retarget"]), load_trajectory()
    est = load_force_calibration(tiny_kit["deployment"], 30.0)
    with Lab(seed=5, camera_size=(48, 64), glove=False) as lab, HandDriver(lab.ports["hand"]) as hand, \
            ArmDriver(lab.ports["arm"]) as arm:
        rig = lab_rig(lab, hand, arm)
        def rollout(n, estimator=None, estop=None):
            lab.world.new_trial()
            hand.reset_trip()
            w = RolloutLogWriter(tmp_path / "logs", n, "S1", "force_target")
            res = run_rollout(rig, runner, estimator or est, rt, traj, p, w, estop or EStop())
            w.label("no_grasp")
            return res, read_rollout_log(tmp_path / "logs" / f"rollout-{n:04d}.jsonl")
        yield lab, hand, rig, est, rollout
    runner.close()


def _opened(lab):
    lab.advance(0.5)
    return lab.world.hand.u_cmd[2:].max() < 0.05


def test_grip_loop_force_limit_and_frozen_estimate(grip_rig):
    lab, hand, rig, est, rollout = grip_rig
    res, log = rollout(1, _Estimate(est, at=20, add=5.0))                       # the estimate over the force limit
    assert res.status == "limit" and "force" in res.note and res.steps == 19, (res.status, res.note, res.steps)
    assert res.limit_cause == "grip" and log.end["limit_cause"] == "grip"     # the policy's squeeze: a failure of its arm
    assert res.unsafe == [] and _opened(lab)
    res, log = rollout(2, _Estimate(est, at=20, freeze=[0.8, 0.8, 0.0, 0.0, 0.0]))    # the estimate freezes in contact
    assert res.status == "completed" and "stayed exactly" in log.end["grip_fault"], log.end
    after = np.arange(log.n_steps) >= 20 + 9                                    # 0.3 s of identical estimates later
    assert np.array_equal(log.steps["flex_cmd"][after], log.steps["action"][after])       # the loop let go


def test_grip_loop_estop_and_frozen_servo(grip_rig):
    from gift.rig import EStop
    lab, hand, rig, est, rollout = grip_rig
    estop, n, wait = EStop(), [0], rig.wait
    def press_at_15(dt):
        n[0] += 1
        if n[0] == 15: estop.press("operator pressed e-stop")
        wait(dt)
    rig.wait = press_at_15
    res, log = rollout(3, estop=estop)
    rig.wait = wait
    assert (res.status, res.steps, res.unsafe) == ("estop", 15, []) and _opened(lab)
    assert log.end["status"] == "estop" and log.steps["flex_cmd"].shape == (15, 5)
    n[0] = 0
    def freeze_at_10(dt):
        n[0] += 1
        if n[0] == 10: lab.hand.freeze_servo(4)
        wait(dt)
    rig.wait = freeze_at_10
    res, log = rollout(4)
    rig.wait = wait
    assert res.status == "crashed" and "telemetry frozen" in res.note and res.unsafe == [], (res.status, res.note)
    assert _opened(lab)


def test_grip_loop_pulled_cable(grip_rig):
    lab, hand, rig, est, rollout = grip_rig
    n, wait = [0], rig.wait
    def unplug_at_10(dt):
        n[0] += 1
        if n[0] == 10: lab.hand.close()                                        # the hand's USB cable pulled
        wait(dt)
    rig.wait = unplug_at_10
    res, log = rollout(5)
    # the loop ends with the rollout, the hand named; that it could not be opened is said, never hidden
    assert res.status == "crashed" and log.end["status"] == "crashed", (res.status, res.note)
    assert "HandError" in res.note, res.note
    assert res.steps == 10 and log.steps["flex_cmd"].shape == (10, 5)
    assert res.unsafe and res.unsafe[0].startswith("THE HAND MAY STILL BE CLOSED"), res.unsafe
    assert log.end["unsafe"] == res.unsafe
