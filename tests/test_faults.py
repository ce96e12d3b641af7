"""The fault-injection suite: the emulators' fault hooks, real process kills, a full disk, bad files, tampering and
fuzzed decoders. Each test records what it injected, what the kit recovered and what was lost in FAULTS; the
session's summary prints the table (the README's is a copy of it)."""
import json, math, os, resource, signal, subprocess, sys, textwrap, time
from pathlib import Path
import numpy as np
import pytest
from hypothesis import given, settings, HealthCheck, strategies as st
from conftest import run_gift

FAULTS = []

def record(area, fault, injected, recovered, lost, note=""):
    FAULTS.append(dict(area=area, fault=fault, injected=int(injected), recovered=int(recovered), lost=int(lost), note=note))

@pytest.fixture(scope="module", autouse=True)
def summary():
    yield
    if FAULTS:
        out = Path(os.environ.get("GIFT_FAULT_SUMMARY", "/tmp/gift-fault-summary.json"))
        out.write_text(json.dumps(FAULTS, indent=1))
        tot = {k: sum(f[k] for f in FAULTS) for k in ("injected", "recovered", "lost")}
        print(f"\nfault suite: {len(FAULTS)} scenarios, {tot['injected']} faults injected, {tot['recovered']} recovered, {tot['lost']} data lost ({out})")

# ---------------------------------------------------------------- the glove link, during a capture
def _capture(tmp_path, faults=None, script=None, seconds=3.0):
    from gift.sim.glove_emulator import GloveEmulator, GraspCycle
    from gift.glove import GloveDriver
    from gift.capture import CaptureSession, load_session, session_qa
    emu = GloveEmulator(hand=GraspCycle(1), seed=1, realtime=True, faults=faults).start()
    drv = GloveDriver(emu.port).connect()
    try:
        cs = CaptureSession(tmp_path / "s", drv, lambda: [], operator="fault-suite").start()
        if script: script(cs, emu)
        else: cs.record(seconds)
        cs.stop()
    finally: drv.close(); emu.close()
    s = load_session(tmp_path / "s")
    return emu, drv, s, session_qa(s)

def test_glove_byte_faults_keep_every_good_sample(tmp_path):
    from gift.sim.glove_emulator import GloveFaults
    emu, drv, s, qa = _capture(tmp_path, GloveFaults(garbage=0.01, drop_byte=0.004, corrupt=0.004, duplicate=0.004))
    inj = emu.injected
    first, last = int(s.glove["seq"].min()), int(s.glove["seq"].max())            # the session's span (before and after it: not recorded)
    sent = last - first + 1
    mangled = inj["corrupt"] + inj["drop_byte"]                                    # a corrupted frame is lost by design (its CRC fails)
    got = len(np.unique(s.glove["seq"]))
    lost = max(0, sent - got - mangled)
    f = qa["glove_faults"]
    assert f["crc_errors"] + f["bad_headers"] >= 1 and f["garbage_bytes"] > 0 and lost == 0, (inj, f, sent, got)
    assert len(s.glove["seq"]) == got                                                # duplicates were dropped, not recorded twice
    record("glove link", "garbage, dropped and duplicated bytes, bad CRCs", inj["garbage"] + inj["drop_byte"] + inj["corrupt"] + inj["duplicate"],
           inj["garbage"] + inj["duplicate"], lost, f"{mangled} mangled frames discarded (their data was never received intact)")

def test_glove_stall_and_unplug_during_capture(tmp_path):
    def script(cs, emu):
        cs.record(1.0); emu.stall(0.4); cs.record(1.0)
        emu.unplug(); cs.record(0.6); emu.replug(); cs.record(1.5)
    emu, drv, s, qa = _capture(tmp_path, script=script)
    seq = s.glove["seq"]
    boots = np.flatnonzero(np.diff(seq) < 0)
    assert len(boots) == 1, "the replugged glove boots again: its sequence restarts once"
    before, after = seq[:boots[0] + 1], seq[boots[0] + 1:]
    assert (np.diff(before) == 1).all() and (np.diff(after) == 1).all()              # nothing lost inside either stretch
    assert drv.counts["reconnects"] >= 1 and qa["glove_faults"]["reconnects"] >= 1
    record("glove link", "stall 0.4 s, unplug and replug mid-capture", 2, 2, 0, f"{len(before)} samples before, {len(after)} after, none lost within")

def test_disk_full_during_capture_keeps_what_was_written(tmp_path):
    code = textwrap.dedent(f"""
        import resource, signal, sys
        signal.signal(signal.SIGXFSZ, signal.SIG_IGN)
        resource.setrlimit(resource.RLIMIT_FSIZE, (400_000, 400_000))           # the disk fills up after ~400 kB per file
        from gift.sim.operator import capture_emulated
        try: capture_emulated(sys.argv[1], seed=2, seconds=60.0)
        except OSError as e: print("ERROR", e); sys.exit(3)
    """)
    r = subprocess.run([sys.executable, "-c", code, str(tmp_path / "s")], capture_output=True, text=True, timeout=300)
    assert r.returncode == 3 and "ERROR" in r.stdout and "File too large" in r.stdout, (r.returncode, r.stdout[-500:], r.stderr[-500:])
    from gift.capture import load_session
    s = load_session(tmp_path / "s")
    n = len(s.glove["seq"])
    assert s.recovered and n > 500 and (np.diff(s.glove["seq"]) == 1).all()
    record("process", "disk full during capture (file size limit)", 1, 1, 0, f"clear OSError; {n} samples before it readable, recovered")

# ---------------------------------------------------------------- the hand link
@pytest.fixture
def lab():
    from gift.sim.lab import Lab
    from gift.hand import HandDriver
    from gift.arm import ArmDriver
    with Lab(seed=4) as lab:
        lab.world.new_trial()
        with HandDriver(lab.ports["hand"]) as hand, ArmDriver(lab.ports["arm"]) as arm: yield lab, hand, arm

def test_hand_boot_text_and_misaligned_frames(lab):
    lab_, hand, _ = lab
    injected = 0
    for k in range(60):
        if k % 10 == 3: lab_.hand.boot_text(); injected += 1
        if k % 10 == 7: lab_.hand.inject(b"\x05\x01\x02"); injected += 1                # a stray, misaligned fragment
        lab_.advance(1 / 30); r = hand.read()
        assert r.position_deg.shape == (7,)
    record("hand link", "boot text and misaligned bytes in the stream", injected, injected, 0, f"{hand.counts['read_retries']} SDK reads retried")

def test_hand_frozen_servo_stops_safely(lab):
    from gift.hand import HandError
    lab_, hand, _ = lab
    from gift.spec import ACT_HI, ACT_LO
    hand.command(ACT_LO + 0.5 * (ACT_HI - ACT_LO)); lab_.advance(0.5)
    lab_.hand.freeze_servo(4)
    with pytest.raises(HandError, match="telemetry frozen"):
        for _ in range(40): lab_.advance(1 / 30); hand.read()
    assert hand.tripped and "frozen" in hand.tripped
    lab_.advance(0.5)
    assert lab_.world.hand.u_cmd[2:].max() < 0.05, "the hand was told to open"
    with pytest.raises(HandError, match="stopped"): hand.command(ACT_LO)
    record("hand link", "a servo stops reporting (all seven channels freeze)", 1, 1, 0, "detected after 15 identical readings; hand opened, commands refused")

def test_hand_over_temperature_opens_it(lab):
    lab_, hand, _ = lab
    lab_.world.hand.temp_c[3] = 71.0; lab_.advance(0.05)
    v = hand.check(hand.read())
    assert v and "temperature" in v[0] and hand.tripped
    lab_.advance(0.3); assert lab_.world.hand.u_cmd[2:].max() < 0.05
    record("hand link", "over-temperature servo", 1, 1, 0, "limit tripped, hand opened")

# ---------------------------------------------------------------- the arm bus
def test_arm_checksum_errors_and_a_silent_motor(lab):
    from gift.arm import ArmError
    lab_, _, arm = lab
    lab_.arm.corrupt_replies = 0.03
    poses = [arm.pose() for _ in range(30)]
    assert all(p.shape == (5,) for p in poses)
    corrupted = lab_.arm.counts["corrupted_replies"]
    lab_.arm.corrupt_replies = 0.0
    lab_.arm.mute(3)
    with pytest.raises(ArmError, match="Fix: check the daisy-chain"): arm.pose()
    lab_.arm.mute(3, False)
    assert arm.pose().shape == (5,)
    record("arm bus", "corrupted replies (3 % of replies) and a motor that does not answer", corrupted + 1, corrupted + 1, 0,
           "corrupted replies retried; the silent motor is a clear ArmError; it answers again after")

# ---------------------------------------------------------------- process kills
def _kill_when(p, cond, timeout=240):
    try:
        end = time.time() + timeout
        while time.time() < end and not cond():
            if p.poll() is not None: raise AssertionError(f"the process ended early ({p.returncode}): {p.stdout.read().decode()[-1500:]}")
            time.sleep(0.05)
        p.send_signal(signal.SIGKILL); p.wait(timeout=10)
    finally:
        if p.poll() is None: p.kill()

def test_sigkill_during_training_resumes_exactly(tiny_kit, tmp_path):
    ds = tiny_kit["dir"] / "ds"
    out = tmp_path / "killed"
    p = subprocess.Popen([sys.executable, "-c", "import sys; from gift.policy import TrainConfig, train; "
                          f"train(TrainConfig.small(dataset_root={str(ds)!r}, variant='with_force', steps=12, save_every=3), {str(out)!r}, progress=False)"],
                         stdout=subprocess.PIPE, stderr=subprocess.STDOUT)
    _kill_when(p, lambda: (out / "checkpoints" / "000006").exists())
    assert not (out / "checkpoints" / "000012").exists()
    from gift.policy import TrainConfig, train
    r = train(TrainConfig.small(dataset_root=str(ds), variant="with_force", steps=12, save_every=3), out, resume=True, progress=False)
    ref = train(TrainConfig.small(dataset_root=str(ds), variant="with_force", steps=12, save_every=3), tmp_path / "ref", progress=False)
    a, b = [x["loss"] for x in r["losses"]], [x["loss"] for x in ref["losses"]]
    assert len(a) == 12 and np.allclose(a, b, atol=1e-6), (a, b)
    assert not list((out / "checkpoints").glob("*.tmp"))                             # a half-written checkpoint is never "last"
    record("process", "SIGKILL during training", 1, 1, 0, "resumed from the last complete checkpoint; the losses equal an uninterrupted run's")

def _helpers_gone(marker: str, within_s: float = 15.0) -> bool:
    "No process whose command line names `marker` is left (the helper sees its stdin close and exits)."
    def alive():
        for cmd in Path("/proc").glob("[0-9]*/cmdline"):
            try:
                if marker.encode() in cmd.read_bytes(): return True
            except OSError: pass
        return False
    t = time.monotonic() + within_s
    while alive() and time.monotonic() < t: time.sleep(0.2)
    return not alive()

def test_sigkill_during_dataset_build_then_rebuild(tiny_kit, tmp_path):
    from gift.sim.operator import capture_emulated
    sessions = [capture_emulated(tmp_path / f"s{k}", seed=10 + k, seconds=2.0, calibration_path=tiny_kit["dir"] / "glove.json", camera_size=(48, 64)) for k in range(4)]
    out = tmp_path / "ds"
    p = subprocess.Popen([sys.executable, "-m", "gift.cli", "dataset", "build", *map(str, sessions), "--out", str(out)],
                         stdout=subprocess.PIPE, stderr=subprocess.STDOUT)
    building = out.with_name("ds.building")
    _kill_when(p, lambda: len(list(building.glob("videos/*/*/*.mp4"))) >= 1 or len(list(building.glob("data/*/*.parquet"))) >= 1)
    assert building.exists() and not out.exists()                                  # the half-built dataset is never at --out
    assert _helpers_gone("serve_prepare"), "the build's prefetch helper outlived the killed build"
    run_gift("dataset", "build", *sessions, "--out", out)
    assert not building.exists()
    from lerobot.datasets.lerobot_dataset import LeRobotDataset
    ds = LeRobotDataset("local/gift_cup", root=out, video_backend="pyav")
    assert ds.num_episodes == 4
    record("process", "SIGKILL during dataset build", 1, 1, 0, "the half-built folder is set aside; the rebuild has every episode")

# ---------------------------------------------------------------- bad files
def _bad_variants(raw: dict, field: str):
    wrong = 12345 if isinstance(raw[field], str) else "many"
    return {"truncated": None, "wrong type": {**raw, field: wrong}, "NaN": {**raw, field: float("nan")},
            "older schema": {**raw, "version": 0}, "wrong shape": {**raw, field: [1.0, 2.0]}}

def test_bad_files_name_the_file_field_and_fix(tiny_kit, tmp_path):
    from gift.files import FileProblem
    from gift.glove_calibration import load_glove_calibration
    from gift.retarget import load_retarget
    from gift.force import load_force_calibration
    from gift.protocol import Protocol, load_protocol, save_protocol
    from gift.stats import read_summary_csv
    from gift.rollout_log import read_rollout_log
    from gift.checkpoints import load_policy
    save_protocol(Protocol(), tmp_path / "protocol.json")
    files = {"glove calibration": (tiny_kit["dir"] / "glove.json", load_glove_calibration),
             "retargeting fit": (tiny_kit["retarget"], load_retarget),
             "force calibration": (tiny_kit["deployment"], load_force_calibration),
             "protocol": (tmp_path / "protocol.json", load_protocol)}
    n = 0
    for name, (path, loader) in files.items():
        raw = json.loads(Path(path).read_text())
        field = next(k for k in raw if k not in ("schema", "version", "sha256"))
        for kind, bad in _bad_variants(raw, field).items():
            q = tmp_path / f"bad-{name.replace(' ', '_')}-{kind.replace(' ', '_')}.json"
            q.write_text(Path(path).read_text()[: len(Path(path).read_text()) // 2] if bad is None else json.dumps(bad))
            with pytest.raises(FileProblem) as e: loader(q)
            assert str(q) in str(e.value) and "Fix:" in str(e.value), (name, kind, str(e.value))
            n += 1
    with pytest.raises(FileProblem, match="glove"): load_glove_calibration(tiny_kit["dir"] / "glove.json", glove_id="GIFT-OTHER-0042")
    n += 1
    (tmp_path / "s.csv").write_text("rollout,session,policy,outcome,hold_median_n\n1,S1,with_force,held,NaN\n")
    with pytest.raises(FileProblem, match="hold_median_n"): read_summary_csv(tmp_path / "s.csv")
    (tmp_path / "t.csv").write_text("rollout,session,policy\n1,S1")
    with pytest.raises(FileProblem, match="missing column"): read_summary_csv(tmp_path / "t.csv")
    (tmp_path / "rollout-0001.jsonl").write_text('{"kind": "header", "schema": "gift.rollout_log", "version": 0}\n')
    with pytest.raises(FileProblem, match="version"): read_rollout_log(tmp_path / "rollout-0001.jsonl")
    ck = tmp_path / "ckpt" / "pretrained_model"; ck.mkdir(parents=True)
    (ck / "model.pt").write_bytes(b"pickle")
    with pytest.raises(FileProblem, match="model.safetensors"): load_policy(tmp_path / "ckpt")
    n += 4
    record("bad files", "truncated, wrong types, NaN, wrong shapes, older schema, another glove, pickle checkpoint", n, n, 0,
           "every one a FileProblem naming the file, the field and the fix")

# ---------------------------------------------------------------- protocol integrity
def _reseal(path, edit, out=None):
    "What a forger without the session key does: edit the records, then recompute the plain hash chain."
    from gift.rollout_log import _seal
    import hashlib
    h, lines = hashlib.sha256(), []
    for raw in path.read_text().splitlines():
        r = edit(json.loads(raw))
        if "sha256" in r: r["sha256"] = _seal(h, r)
        line = json.dumps(r, separators=(",", ":")); lines.append(line); h.update((line + "\n").encode())
    (out or path).write_text("\n".join(lines) + "\n")
    return out or path

def test_tampered_forged_copied_and_out_of_order_logs(tmp_path):
    from gift.files import FileProblem
    from gift.protocol import Protocol, create_session_key, freeze_protocol, load_protocol, protocol_hash, read_session_key
    from gift.stats import write_synthetic_log, analyse_input
    freeze_protocol(Protocol(rollouts_per_policy=2, vision_only_rollouts=0), tmp_path / "p.json")
    create_session_key(tmp_path / "p.json")
    p, key = load_protocol(tmp_path / "p.json"), read_session_key(tmp_path / "p.json"); h = protocol_hash(p)
    logs, n = tmp_path / "logs", 0
    order = [(1, 1, "with_force"), (2, 3, "with_force"), (3, 2, "without_force")]          # slot 3 run before slot 2
    for k, slot, pol in order:
        path = write_synthetic_log(logs, k, "S1", pol, hold_n=1.5, protocol_sha256=h, seed=k, key=key)
        raw = path.read_text().splitlines(); hd = json.loads(raw[0]); hd["slot"] = slot; raw[0] = json.dumps(hd, separators=(",", ":"))
        path.write_text("\n".join(raw) + "\n")
    rep = analyse_input(logs, tmp_path / "p.json"); n += 3
    assert len(rep["excluded"]) == 3 and all("edited after recording" in x["reason"] for x in rep["excluded"])   # the header edit broke the seals
    path = write_synthetic_log(tmp_path / "logs2", 1, "S1", "without_force", hold_n=1.5, protocol_sha256=h, key=key)
    rep2 = analyse_input(tmp_path / "logs2", tmp_path / "p.json")
    assert rep2["schedule_deviations"] == [] and rep2["excluded"] == [] and rep2["verification"]["unverified"] == []
    def lower_force(r):
        if r.get("kind") == "step" and r["force"][0] > 1: r["force"][0] = 0.5
        return r
    _reseal(path, lower_force); n += 1                                                # edited and re-hashed without the key
    rep3 = analyse_input(tmp_path / "logs2", tmp_path / "p.json")
    assert "edited after recording" in rep3["excluded"][0]["reason"]
    path = write_synthetic_log(tmp_path / "logs3", 1, "S1", "without_force", hold_n=1.5, protocol_sha256=h, key=key)
    (tmp_path / "logs3" / "rollout-0002.jsonl").write_bytes(path.read_bytes()); n += 1    # one rollout counted twice
    with pytest.raises(FileProblem, match="the same recording as rollout-0001.jsonl"): analyse_input(tmp_path / "logs3", tmp_path / "p.json")
    (tmp_path / "logs3" / "rollout-0002.jsonl").unlink()
    _reseal(path, lambda r: dict(r, rollout=2) if r.get("kind") == "header" else r, tmp_path / "logs3" / "rollout-0002.jsonl")
    path.unlink(); n += 1                                                             # renumbered and re-hashed
    assert "edited after recording" in analyse_input(tmp_path / "logs3", tmp_path / "p.json")["excluded"][0]["reason"]
    unkeyed = write_synthetic_log(tmp_path / "logs4", 1, "S1", "with_force", hold_n=1.5, protocol_sha256=h); n += 1
    rep5 = analyse_input(tmp_path / "logs4", tmp_path / "p.json")
    assert "unverified" in rep5["excluded"][0]["reason"] and rep5["verification"]["unverified"] == [1]
    assert analyse_input(tmp_path / "logs4", tmp_path / "p.json", count_unverified=True)["excluded"] == []
    other = Protocol(rollouts_per_policy=3, vision_only_rollouts=0); freeze_protocol(other, tmp_path / "p2.json")
    with pytest.raises(FileProblem, match="recorded under another protocol"): analyse_input(logs, tmp_path / "p2.json")
    rep4 = analyse_input(logs, tmp_path / "p2.json", allow_other_protocol=True); n += 3
    assert len(rep4["protocol_mismatch"]) == 3
    raw = json.loads((tmp_path / "p.json").read_text()); raw.pop("sha256"); (tmp_path / "nohash.json").write_text(json.dumps(raw))
    r = run_gift("stats", logs, "--protocol", tmp_path / "nohash.json", check=False); n += 1
    assert r.returncode == 2 and "no recorded sha256" in r.stderr and len(r.stderr.strip().splitlines()) == 1, r.stderr
    assert unkeyed.exists()
    record("protocol integrity", "logs edited, edited and re-hashed without the key, copied, renumbered, unsealed; "
           "logs under another protocol; a protocol without its hash", n, n, 0,
           "HMAC seals (session key), one recording counted once, the protocol hash required")

def test_outputs_never_destroy_a_file_and_crafted_json_is_refused(tmp_path):
    "The output rule (a command writes only what it owns), strict JSON, non-regular files, edits after a sealed end."
    from gift.protocol import Protocol, create_session_key, freeze_protocol, load_protocol, protocol_hash, read_session_key
    from gift.stats import write_synthetic_log, analyse_input
    freeze_protocol(Protocol(rollouts_per_policy=2, vision_only_rollouts=0), tmp_path / "p.json")
    create_session_key(tmp_path / "p.json")
    p, key = load_protocol(tmp_path / "p.json"), read_session_key(tmp_path / "p.json")
    logs = tmp_path / "logs"
    log = write_synthetic_log(logs, 1, "S1", "with_force", hold_n=1.5, protocol_sha256=protocol_hash(p), key=key)
    before = {q: q.read_bytes() for q in (tmp_path / "p.json", tmp_path / "p.key", log)}
    n = 0
    for target in (tmp_path / "p.json", tmp_path / "p.key", log):                   # a slip of --json for --protocol
        r = run_gift("stats", logs, "--protocol", tmp_path / "p.json", "--json", target, check=False); n += 1
        assert r.returncode == 2 and len(r.stderr.strip().splitlines()) == 1, r.stderr
    (tmp_path / "elsewhere.json").write_text("{}")
    (tmp_path / "link.json").symlink_to(tmp_path / "elsewhere.json")
    r = run_gift("stats", logs, "--protocol", tmp_path / "p.json", "--json", tmp_path / "link.json", check=False); n += 1
    assert r.returncode == 2 and "symbolic link" in r.stderr and (tmp_path / "elsewhere.json").read_text() == "{}"
    assert all(q.read_bytes() == b for q, b in before.items())
    # one `{}` appended after a sealed log's end: tampering, never a "truncated log" that excludes it quietly
    extra = logs / "rollout-0002.jsonl"
    extra.write_bytes(write_synthetic_log(tmp_path / "l2", 2, "S1", "without_force", hold_n=1.5, seed=2,
                                          protocol_sha256=protocol_hash(p), key=key).read_bytes() + b"{}\n"); n += 1
    reason = analyse_input(logs, tmp_path / "p.json")["excluded"][0]["reason"]
    assert "after the sealed end" in reason and "edited after recording" in reason, reason
    raw = (tmp_path / "p.json").read_text()
    crafted = {"dup.json": raw.replace('"alpha": 0.05', '"alpha": 0.05, "alpha": 0.5'),
               "deep.json": "[" * 1500 + "]" * 1500, "huge-field.json": '{"schema": "' + "x" * 100_000 + '"}'}
    for name, text in crafted.items():
        (tmp_path / name).write_text(text)
        r = run_gift("stats", logs, "--protocol", tmp_path / name, check=False); n += 1
        assert r.returncode == 2 and len(r.stderr) < 2000 and "Traceback" not in r.stderr, (name, r.stderr[-500:])
    os.mkfifo(tmp_path / "fifo.json")
    r = run_gift("stats", logs, "--protocol", tmp_path / "fifo.json", check=False, timeout=60); n += 1
    assert r.returncode == 2 and "not a regular file" in r.stderr, r.stderr
    record("output rule and crafted JSON", "stats --json over its protocol, key, log, through a link; {} after a "
           "sealed end; duplicate keys, 1,500-deep nesting, a 100 kB field, a FIFO", n, n, 0)

def test_out_of_order_slot_is_a_schedule_deviation():
    import pandas as pd
    from gift.protocol import Protocol
    from gift.stats import schedule_deviations
    rows = pd.DataFrame([dict(rollout=1, slot=1, policy="with_force", excluded=None), dict(rollout=2, slot=3, policy="with_force", excluded=None),
                         dict(rollout=3, slot=2, policy="with_force", excluded=None), dict(rollout=4, slot=1, policy="with_force", excluded=None)])
    dev = schedule_deviations(rows.astype(object), Protocol(rollouts_per_policy=2, vision_only_rollouts=0))
    assert len(dev) == 3 and any("out of order" in d["problem"] for d in dev) and any("not the schedule's" in d["problem"] for d in dev), dev
    record("protocol integrity", "out-of-order rollout, wrong policy for a slot, an extension", 3, 3, 0, "listed in schedule_deviations")

# ---------------------------------------------------------------- fuzzed decoders
@settings(max_examples=300, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(st.lists(st.binary(max_size=300), max_size=20))
def test_fuzz_glove_frame_decoder(chunks):
    from gift.glove_protocol import FrameDecoder
    d = FrameDecoder(max_buffer=4096)
    for c in chunks:
        s, others = d.feed(c)
        assert len(d.buf) <= 4096 + 300
    FUZZED.append(sum(map(len, chunks)))

@settings(max_examples=200, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(st.binary(min_size=16, max_size=16 * 8))
def test_fuzz_hand_firmware_frame_parser(data):
    from gift.sim.hand_emulator import HandEmulator
    from gift.sim.world import World
    e = HandEmulator(World(), realtime=False)
    for k in range(0, len(data) - 15, 16): e._handle(data[k:k + 16])
    assert len(e.out) < 1 << 16
    FUZZED.append(len(data))

@settings(max_examples=300, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(st.lists(st.binary(max_size=200), max_size=10))
def test_fuzz_feetech_packet_parser(chunks):
    from gift.sim.arm_emulator import ArmEmulator
    e = ArmEmulator(realtime=False)
    for c in chunks:
        e.rx += c; e._parse()
        assert len(e.rx) <= 260
    FUZZED.append(sum(map(len, chunks)))

FUZZED = []

def test_fuzz_summary():
    record("decoders", "hypothesis fuzz: glove frames, hand firmware frames, Feetech packets", len(FUZZED), len(FUZZED), 0,
           f"{sum(FUZZED):,} random bytes: no crash, no hang, bounded buffers")
