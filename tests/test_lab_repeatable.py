"Seeded and in lockstep, the emulated lab repeats a run exactly, through the real drivers and serial ports."
import numpy as np
import pytest
from gift.sim.lab import Lab
from gift.hand import HandDriver
from gift.arm import ArmDriver, TrajectoryPlayer
from gift.spec import ACT_HI, ACT_LO

# the drivers' reply timeouts run on the wall clock, and a late reply is this test's subject: alone, not beside
# a training
pytestmark = pytest.mark.realtime

def run(seed, late_at=()):
    lab = Lab(seed=seed).start(); lab.world.new_trial()
    arm, hand = ArmDriver(lab.ports["arm"]).connect(), HandDriver(lab.ports["hand"]).connect()
    pl, u, log = TrajectoryPlayer(lab.trajectory), np.zeros(7), []
    u[:2] = 0.5
    try:
        while not pl.done:
            if len(log) in late_at: lab.arm.late_replies = 1           # this step's pose reply comes after the SDK gave up
            goal, phase = pl.tick(trigger=pl.waited_s > 1.0)
            arm.move(goal)
            if phase == "grasp": u[2:] = np.minimum(u[2:] + 0.02, 0.62)
            hand.command(ACT_LO + u * (ACT_HI - ACT_LO)); lab.advance(1 / 30)
            log.append(np.r_[hand.read_currents()[1], arm.pose()])
    finally:
        arm.close(); hand.close(); lab.close()
    return np.array(log), (lab.world.cup.crushed, lab.world.cup.dropped, lab.world.cup.lifted)

def test_same_seed_same_run():
    a, oa = run(7); b, ob = run(7)
    assert oa == ob and np.array_equal(a, b)

def test_other_seed_other_cup():
    a, _ = run(7); c, _ = run(8)
    assert not np.array_equal(a, c)

def test_late_replies_do_not_shift_the_run():
    "A reply that misses the bus timeout is retried; its leftover must not answer the next read (that would lag the log a step)."
    a, oa = run(7); b, ob = run(7, late_at=(5, 40, 41, 120))
    assert oa == ob and np.array_equal(a, b)
