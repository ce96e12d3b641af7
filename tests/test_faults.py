"""The fault-injection suite: the emulators' fault hooks, real process kills, a full disk, bad files, tampering and
fuzzed decoders. Each test records what it injected, what the kit recovered and what was lost in FAULTS; the
session's summary prints the table (the README's is a copy of it)."""
import itertools, json, math, os, resource, signal, subprocess, sys, textwrap, time
from pathlib import Path
import numpy as np
import pytest
from hypothesis import given, settings, HealthCheck, strategies as st
from conftest import run_gift

FAULTS = []

def record(area, fault, injected, recovered, lost, note=""):
    FAULTS.append(dict(area=area, fault=fault, injected=int(injected), recovered=int(recovered), lost=int(lost), note=note))

# the fuzzed decoders: decoder -> examples run, bytes fed, examples that failed (an exception other than the
# decoder's own one-line refusal, a buffer over its bound); counted by `fuzzing` as each example runs
FUZZED = {}

class fuzzing:
    "Count one fuzzed example of `decoder` (`with fuzzing(name, n_bytes):` around it): run, and whether it failed."
    def __init__(self, decoder: str, n_bytes: int):
        self.row = FUZZED.setdefault(decoder, dict(examples=0, bytes=0, failed=0))
        self.row["examples"] += 1
        self.row["bytes"] += n_bytes
    def __enter__(self): return self
    def __exit__(self, kind, *_):
        self.row["failed"] += kind is not None
        return False

def fuzz_row(fuzzed: dict) -> tuple:
    "The decoders' row of the fault table, counted from what the fuzzers ran: (injected, recovered, lost, note)."
    n, failed = sum(r["examples"] for r in fuzzed.values()), sum(r["failed"] for r in fuzzed.values())
    return n, n - failed, failed, f"{sum(r['bytes'] for r in fuzzed.values()):,} random bytes over {len(fuzzed)} decoders"

def test_the_fuzz_row_counts_what_ran():
    rows = {}
    global FUZZED
    kept, FUZZED = FUZZED, rows
    try:
        with fuzzing("a", 10): pass
        with pytest.raises(AssertionError):
            with fuzzing("a", 5): assert False
        with fuzzing("b", 1): pass
    finally: FUZZED = kept
    assert fuzz_row(rows) == (3, 2, 1, "16 random bytes over 2 decoders")

@pytest.fixture(scope="module", autouse=True)
def summary(tmp_path_factory):
    yield
    if FUZZED:
        record("decoders", "hypothesis fuzz: glove frames, hand firmware frames, Feetech packets, recorded MCAP "
               "messages, probe records", *fuzz_row(FUZZED))
    if FAULTS:
        # this run's own folder (a lab refreshing the results page names a file: GIFT_FAULT_SUMMARY)
        out = Path(os.environ.get("GIFT_FAULT_SUMMARY") or tmp_path_factory.mktemp("faults") / "fault-summary.json")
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
    # recovery itself on a full disk, then retried: the recording is never lost
    stream = tmp_path / "s" / "streams.mcap"
    recording = stream.read_bytes()
    full = textwrap.dedent("""
        import resource, signal, sys
        signal.signal(signal.SIGXFSZ, signal.SIG_IGN)
        resource.setrlimit(resource.RLIMIT_FSIZE, (50_000, 50_000))
        from gift.cli import main
        sys.exit(main(["capture", "recover", sys.argv[1]]))
    """)
    r = subprocess.run([sys.executable, "-c", full, str(tmp_path / "s")], capture_output=True, text=True, timeout=120)
    assert r.returncode == 2 and "File too large" in r.stderr and "Traceback" not in r.stderr, r.stderr[-800:]
    assert (tmp_path / "s" / "streams.mcap.interrupted").read_bytes() == recording
    for _ in range(2): run_gift("capture", "recover", tmp_path / "s")                 # retried, then once more
    assert (tmp_path / "s" / "streams.mcap.interrupted").read_bytes() == recording
    assert len(load_session(tmp_path / "s").glove["seq"]) == n
    record("process", "disk full during `gift capture recover`, then retried twice", 1, 1, 0,
           f"the recording kept byte for byte as streams.mcap.interrupted; the retry recovers all {n} samples")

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
    assert hand.trip_cause == "device"                   # not the grip's: a protocol excludes it and runs its slot again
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
    p = subprocess.Popen([sys.executable, "-c", "import sys; from gift.train_config import TrainConfig; from gift.training import train; "
                          f"train(TrainConfig.small(dataset_root={str(ds)!r}, variant='with_force', steps=12, save_every=3), {str(out)!r}, progress=False)"],
                         stdout=subprocess.PIPE, stderr=subprocess.STDOUT)
    _kill_when(p, lambda: (out / "checkpoints" / "000006").exists())
    assert not (out / "checkpoints" / "000012").exists()
    from gift.train_config import TrainConfig
    from gift.training import train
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
    scratch = lambda: [d / "dataset" for d in tmp_path.glob(".ds.building-*")]       # the build's own, beside --out
    _kill_when(p, lambda: any(len(list(b.glob("videos/*/*/*.mp4"))) or len(list(b.glob("data/*/*.parquet"))) for b in scratch()))
    assert scratch() and not out.exists()                                          # the half-built dataset is never at --out
    assert _helpers_gone("serve_prepare"), "the build's prefetch helper outlived the killed build"
    run_gift("dataset", "build", *sessions, "--out", out)
    assert not list(tmp_path.glob(".ds.building-*"))                               # the killed build's scratch cleared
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
def _reseal(path, edit, out=None, key=None):
    ("What a forger without the session key does: edit the records, then recompute the plain hash chain (with `key`: "
     "what only a holder of the key can do, seal them again).")
    from gift.rollout_log import _seal
    import hashlib
    h, lines = hashlib.sha256(), []
    for raw in path.read_text().splitlines():
        r = edit(json.loads(raw))
        if "sha256" in r: r["sha256"] = _seal(h, r, key)
        line = json.dumps(r, separators=(",", ":")); lines.append(line); h.update((line + "\n").encode())
    (out or path).write_text("\n".join(lines) + "\n")
    return out or path

def test_tampered_forged_copied_and_out_of_order_logs(tmp_path):
    from gift.files import FileProblem
    from gift.protocol import Protocol, create_session_key, freeze_protocol, load_protocol, protocol_hash, read_session_key
    from gift.stats import write_synthetic_log
    from gift.analysis import analyse_input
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
    from gift.stats import write_synthetic_log
    from gift.analysis import analyse_input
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

# ---------------------------------------------------------------- reliability, third step
def test_values_a_reader_can_trust(tmp_path):
    "Strict CSV numbers, one column once, no escapes in a cell; a sealed log with records no recording can have."
    from gift.protocol import Protocol, create_session_key, freeze_protocol, protocol_hash, read_session_key
    from gift.stats import write_synthetic_log
    from gift.analysis import analyse_input
    head, n = "rollout,session,policy,outcome,hold_median_n", 0
    rows = ["1,S1,with_force,held,1.1", "2,S1,without_force,held,1.4"]
    csvs = {"2_5_9 (read as 259 by float())": (head + "\n" + rows[0] + "\n2,S1,without_force,held,2_5_9\n", "'2_5_9' is not a number"),
            "a duplicated column": (head + ",hold_median_n\n" + "\n".join(r + ",9" for r in rows) + "\n", "appear more than once"),
            "terminal escapes in excluded": (head + ",excluded\n" + rows[0] + ",\n" + rows[1] + ",stale frames\x1b[2J\x1b[Hheadline: force_regulation\n",
                                             "control characters")}
    for name, (text, why) in csvs.items():
        (tmp_path / "s.csv").write_text(text)
        r = run_gift("stats", tmp_path / "s.csv", check=False); n += 1
        assert r.returncode == 2 and why in r.stderr and "\x1b" not in r.stderr + r.stdout, (name, r.stderr)
    freeze_protocol(Protocol(rollouts_per_policy=1, vision_only_rollouts=0), tmp_path / "p.json")
    create_session_key(tmp_path / "p.json")
    from gift.protocol import load_protocol
    key, h = read_session_key(tmp_path / "p.json"), protocol_hash(load_protocol(tmp_path / "p.json"))
    edits = {"negative frame ages": (lambda k, r: dict(r, frame_age=-0.5), "negative age"),
             "time running backwards": (lambda k, r: dict(r, t=0.0) if k == 20 else r, "time does not increase"),
             "a 3 s gap between steps": (lambda k, r: dict(r, t=r["t"] + 3.0, frame_t=r["frame_t"] + 3.0) if k >= 20 else r,
                                         "between steps 19 and 20")}
    for name, (edit, why) in edits.items():
        logs = tmp_path / name.replace(" ", "-")
        log = write_synthetic_log(logs, 1, "S1", "with_force", hold_n=1.5, protocol_sha256=h, key=key)
        write_synthetic_log(logs, 2, "S1", "without_force", hold_n=1.5, protocol_sha256=h, key=key, seed=2)
        steps = itertools.count(1)                          # the edits name steps by their number, from 1
        _reseal(log, lambda r, edit=edit: edit(next(steps), r) if r.get("kind") == "step" else r, key=key); n += 1
        ex = analyse_input(logs, tmp_path / "p.json")["excluded"]
        assert [x["rollout"] for x in ex] == [1] and "impossible records" in ex[0]["reason"] and why in ex[0]["reason"], ex
    record("values", "CSV: 2_5_9, a duplicated column, terminal escapes; logs sealed with the key holding negative "
           "frame ages, time running backwards, a 3 s gap", n, n, 0,
           "CSVs refused by line and column (exit 2); the logs excluded as impossible records, by step")

def _edit_rehash(path, **change):
    from gift.protocol import Protocol, protocol_hash
    d = json.loads(Path(path).read_text()); d.update(change)
    q = {k: v for k, v in d.items() if k not in ("schema", "version", "sha256", "seal")}
    for k in ("grip_fingers", "hold_phases", "probe_roi"): q[k] = tuple(q[k])
    d["sha256"] = protocol_hash(Protocol(**q))
    Path(path).write_text(json.dumps(d, indent=2))

def test_a_frozen_protocol_is_final(tiny_kit, tmp_path, capsys):
    "The keyed seal, a probe and a key per protocol, the receipt."
    from conftest import register_args
    from types import SimpleNamespace
    from gift.cli import main
    def run_gift(*args, check=True):                          # in this process: the same command line, imported once
        rc = main([str(a) for a in args])
        out, err = capsys.readouterr()
        assert not check or rc == 0, err
        return SimpleNamespace(returncode=rc, stdout=out, stderr=err)
    from gift.protocol import load_protocol, probe_path, protocol_hash
    from gift.registration import verify_artefacts
    ev, n = tmp_path / "ev", 0
    r = run_gift(*register_args(tiny_kit, ev / "protocol.json", "rollouts_per_policy=1", "vision_only_rollouts=0", probe=True))
    receipt = next(l for l in r.stdout.splitlines() if l.startswith("protocol receipt:"))
    sha = receipt.split("sha256 ")[1].split(",")[0]
    assert sha == protocol_hash(load_protocol(ev / "protocol.json"))
    first = probe_path(ev / "protocol.json").read_bytes()
    run_gift(*register_args(tiny_kit, ev / "second.json", "rollouts_per_policy=2", probe=True)); n += 1
    assert probe_path(ev / "protocol.json").read_bytes() == first and probe_path(ev / "second.json").exists()
    assert verify_artefacts(load_protocol(ev / "protocol.json"), ev / "protocol.json") == []
    r = run_gift(*register_args(tiny_kit, ev / "protocol"), check=False); n += 1               # beside protocol.json
    assert r.returncode == 2 and "NAME.json" in r.stderr and len(list(ev.glob("*.key"))) == 2, r.stderr
    (ev / "logs").mkdir()
    (ev / "logs" / "rollout-0001.jsonl.part").write_bytes(b"")                  # a power cut in its first second
    r = run_gift("rollout", "status", "--protocol", ev / "protocol.json", "--logs", ev / "logs", check=False); n += 1
    assert r.returncode == 0 and "another protocol" not in r.stdout + r.stderr, r.stdout + r.stderr
    sealed = (ev / "protocol.json").read_bytes()
    _edit_rehash(ev / "protocol.json", alpha=0.5)                                # before any log
    for cmd in (["rollout", "status", "--protocol", ev / "protocol.json", "--logs", ev / "logs"],
                ["stats", ev / "logs", "--protocol", ev / "protocol.json"]):
        r = run_gift(*cmd, check=False); n += 1
        assert r.returncode == 2 and "tampered" in r.stderr and len(r.stderr.strip().splitlines()) == 1, r.stderr
    d = json.loads(sealed); d.pop("seal"); (ev / "protocol.json").write_text(json.dumps(d)); n += 1
    r = run_gift("rollout", "status", "--protocol", ev / "protocol.json", "--logs", ev / "logs", check=False)
    assert r.returncode == 2 and "without its seal" in r.stderr, r.stderr
    (ev / "protocol.json").write_bytes(sealed)
    from gift.stats import write_synthetic_log
    from gift.protocol import read_session_key
    logs = tmp_path / "logs"
    for k, pol in ((1, "with_force"), (2, "without_force")):
        write_synthetic_log(logs, k, "S1", pol, hold_n=1.5, protocol_sha256=sha, seed=k, key=read_session_key(ev / "protocol.json"))
    assert run_gift("stats", logs, "--protocol", ev / "protocol.json", "--expect-sha256", sha[:12]).returncode == 0
    r = run_gift("stats", logs, "--protocol", ev / "second.json", "--expect-sha256", sha, check=False); n += 1
    assert r.returncode == 2 and "is not the receipt's" in r.stderr, r.stderr
    record("protocol integrity", "a registered protocol edited and re-hashed (status and stats), its seal removed; a second "
           "protocol in the same folder; `protocol` beside `protocol.json`; another protocol than the receipt's; an empty "
           ".part from a power cut", n, n, 0, "keyed seal (`tampered`), NAME.force_probe.json and NAME.key per protocol, "
           "`--expect-sha256`; the empty .part is an interrupted rollout")

def test_no_traceback_on_damaged_recordings_and_datasets(tiny_kit, tmp_path, capsys):
    "MCAP messages the recorder cannot write, datasets LeRobot would misreport, a probe record that is not one."
    import shutil, pandas as pd
    from gift.cli import main
    def gift(*args):                                          # in this process: the same command line, imported once
        rc = main([str(a) for a in args])
        err = capsys.readouterr().err
        assert "Traceback" not in err and len([l for l in err.splitlines() if l.startswith("gift ")]) <= 1, err
        return rc, err
    from gift.sim.operator import capture_emulated
    from mcap.reader import make_reader
    from mcap.writer import Writer
    n = 0
    src = capture_emulated(tmp_path / "s0", seed=3, seconds=2.0, calibration_path=tiny_kit["dir"] / "glove.json", camera_size=(48, 64))
    def damaged(name, change):
        s = tmp_path / name
        shutil.copytree(src, s)
        with open(s / "streams.mcap", "rb") as f: msgs = [(c.topic, m.log_time, m.data, sc.name, sc.data) for sc, c, m in make_reader(f).iter_messages()]
        with open(s / "streams.mcap", "wb") as f:
            w, ids, done = Writer(f), {}, False
            w.start()
            for topic, t, data, sname, sdata in msgs:
                if topic not in ids: ids[topic] = w.register_channel(topic, "json", w.register_schema(sname, "jsonschema", sdata))
                if topic == "/glove/samples" and not done: data, done = json.dumps(change(json.loads(data))).encode(), True
                w.add_message(ids[topic], log_time=t, data=data, publish_time=t)
            w.finish()
        return s
    def neg(m): m["adc"][0][0] = -5; return m
    for name, change in (("missing-key", lambda m: {k: v for k, v in m.items() if k != "seq"}), ("negative-adc", neg),
                         ("wrong-type", lambda m: [1, 2, 3])):
        s = damaged(name, change)
        before = (s / "streams.mcap").read_bytes()
        for cmd in (["capture", "qa", s], ["dataset", "build", s, "--out", tmp_path / f"ds-{name}"]):
            rc, err = gift(*cmd); n += 1
            assert rc == 2 and " on /glove/samples: " in err, err[-600:]
        assert gift("capture", "recover", s)[0] == 0
        assert (s / "streams.mcap.interrupted").read_bytes() == before
        assert gift("capture", "qa", s)[0] in (0, 1)                               # readable again (flagged: recovered)
    def dataset(name, edit):
        q = tmp_path / name
        shutil.copytree(tiny_kit["dataset"], q)
        edit(q)
        return q
    def info(change):
        def f(q):
            i = json.loads((q / "meta" / "info.json").read_text()); change(i); (q / "meta" / "info.json").write_text(json.dumps(i))
        return f
    def nan_state(q):
        f = next(q.glob("data/*/*.parquet")); df = pd.read_parquet(f)
        df.at[3, "observation.state"] = np.full(13, np.nan, np.float32); df.to_parquet(f)
    broken = {"NaN states": (nan_state, "NaN"), "a wrong state shape": (info(lambda i: i["features"]["observation.state"].update(shape=[12])), "expected [13]"),
              "info.json's fps": (info(lambda i: i.update(fps=15)), "field 'fps'"),
              "wrong frame counts": (info(lambda i: i.update(total_frames=i["total_frames"] + 100)), "field 'total_frames'"),
              "a missing data file": (lambda q: next(q.glob("data/*/*.parquet")).unlink(), "no data files"),
              "a missing video": (lambda q: next(q.glob("videos/*/*/*.mp4")).unlink(), "video")}
    for name, (edit, why) in broken.items():
        q = dataset(name.replace(" ", "-").replace("'", ""), edit)
        rc, err = gift("train", "run", "--dataset", q, "--out", tmp_path / f"t-{q.name}", "--small", "--steps", "1"); n += 1
        assert rc == 2 and why in err and "Hub" not in err, (name, err[-600:])
    record("bad files", "MCAP glove messages missing a key, with a negative ADC reading, of the wrong JSON type (qa, build); "
           "datasets with NaN states, a wrong shape, a wrong fps, wrong counts, a missing data file or video", n, n, 0,
           "one line naming the message or the dataset's file and field; `capture recover` keeps every valid message "
           "and the recording as it was")

def test_no_reader_blocks_on_a_fifo(tiny_kit, tmp_path):
    "Every file the kit reads, replaced by a FIFO (a read would block for ever): a FileProblem, at once."
    import shutil
    sess = tmp_path / "session"
    shutil.copytree(tiny_kit["dir"] / "s0", sess)
    ds = tmp_path / "ds"
    shutil.copytree(tiny_kit["dataset"], ds)
    (tmp_path / "logs").mkdir()
    targets = {"glove calibration": "load_glove_calibration(F)", "retargeting fit": "load_retarget(F)",
               "force calibration": "load_force_calibration(F)", "protocol": "load_protocol(F)",
               "session key": "read_session_key(F.with_suffix('.json'))", "rollout log": "read_rollout_log(F)",
               "summary CSV": "read_summary_csv(F)", "probes.jsonl": "read_probes(F.parent)",
               "session.json": "load_session(F.parent)", "streams.mcap": "load_session(F.parent)",
               "a dataset's data file": "check_dataset(F.parent.parent.parent)", "wrist trajectory": "load_trajectory(F)",
               "a hashed artefact": "sha256_file(F)", "the probe reference": "load_arrays(F)"}
    paths = {"glove calibration": tmp_path / "glove.json", "retargeting fit": tmp_path / "rt.json",
             "force calibration": tmp_path / "force.json", "protocol": tmp_path / "p.json", "session key": tmp_path / "p.key",
             "rollout log": tmp_path / "logs" / "rollout-0001.jsonl", "summary CSV": tmp_path / "s.csv",
             "probes.jsonl": tmp_path / "logs" / "probes.jsonl", "session.json": sess / "session.json",
             "streams.mcap": None, "a dataset's data file": next(ds.glob("data/*/*.parquet")),
             "wrist trajectory": tmp_path / "traj.json", "a hashed artefact": tmp_path / "cal.json",
             "the probe reference": tmp_path / "probe-reference.npz"}
    code = textwrap.dedent("""
        import signal, sys, json
        from pathlib import Path
        from gift.files import FileProblem
        from gift.glove_calibration import load_glove_calibration
        from gift.retarget import load_retarget
        from gift.force import load_force_calibration
        from gift.protocol import load_protocol, read_session_key
        from gift.rollout_log import read_rollout_log
        from gift.stats import read_summary_csv
        from gift.rollouts import read_probes
        from gift.capture import load_session
        from gift.dataset import check_dataset
        from gift.arm import load_trajectory
        from gift.files import load_arrays, sha256_file
        def stuck(*a): raise TimeoutError("blocked")
        signal.signal(signal.SIGALRM, stuck)
        out = {}
        for name, (call, path) in json.loads(sys.argv[1]).items():
            F = Path(path)
            signal.alarm(5)
            try: eval(call); out[name] = "read"
            except FileProblem as e: out[name] = "FileProblem" if str(F) in str(e) or str(F.parent) in str(e) else str(e)
            except TimeoutError: out[name] = "BLOCKED"
            except Exception as e: out[name] = f"{type(e).__name__}: {e}"
            signal.alarm(0)
        print(json.dumps(out))
    """)
    jobs = {}
    for name, call in targets.items():
        q = paths[name] or sess / "streams.mcap"
        if name == "streams.mcap":                                    # a session whose recording is a FIFO
            q = tmp_path / "session2" / "streams.mcap"
            shutil.copytree(sess, q.parent)
        elif name == "session.json": q = (tmp_path / "session3" / "session.json"); shutil.copytree(sess, q.parent)
        if q.exists() or q.is_symlink(): q.unlink()
        os.mkfifo(q)
        jobs[name] = (call, str(q))
    r = subprocess.run([sys.executable, "-c", code, json.dumps(jobs)], capture_output=True, text=True, timeout=300)
    got = json.loads(r.stdout.strip().splitlines()[-1])
    assert got == {k: "FileProblem" for k in targets}, got
    # /dev/zero (a read that never ends, at full CPU) where a file is hashed, parsed or loaded
    zero = subprocess.run([sys.executable, "-c", "from gift.files import *\nfor f in (sha256_file, read_json_object, load_arrays):\n"
                           "    try: f('/dev/zero'); print('read')\n    except FileProblem: print('FileProblem')"],
                          capture_output=True, text=True, timeout=60).stdout.split()
    assert zero == ["FileProblem"] * 3, zero
    record("bad files", f"a FIFO in place of each of {len(got)} files the kit reads (calibrations, protocol, key, log, CSV, "
           "probes, session.json, streams.mcap, a dataset's data file, trajectory, a hashed artefact, the probe "
           "reference); /dev/zero hashed, parsed, loaded", len(got) + 3, len(got) + 3, 0,
           "a FileProblem naming the file, at once: no read blocks (one reader: the regular-file check first)")

def test_dataset_build_owns_only_its_scratch(tiny_kit, tmp_path):
    "A user's X.building kept, a second build to the same --out refused while the first runs, one session once."
    from gift.sim.operator import capture_emulated
    import shutil
    n = 0
    sessions = [capture_emulated(tmp_path / f"s{k}", seed=20 + k, seconds=2.0, calibration_path=tiny_kit["dir"] / "glove.json",
                                 camera_size=(48, 64)) for k in range(3)]
    (tmp_path / "X.building").mkdir(); (tmp_path / "X.building" / "mine.txt").write_text("mine")
    p = subprocess.Popen([sys.executable, "-m", "gift.cli", "dataset", "build", *map(str, sessions), "--out", str(tmp_path / "X")],
                         stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    deadline = time.monotonic() + 120
    while not list(tmp_path.glob(".X.building-*")) and p.poll() is None and time.monotonic() < deadline: time.sleep(0.05)
    r = run_gift("dataset", "build", sessions[0], "--out", tmp_path / "X", check=False); n += 1
    p.communicate(timeout=300)
    assert p.returncode == 0 and r.returncode == 2 and ("another gift command" in r.stderr or "exists" in r.stderr), r.stderr
    import pandas as pd
    frames = sum(len(pd.read_parquet(f)) for f in (tmp_path / "X").glob("data/*/*.parquet"))
    assert json.loads((tmp_path / "X" / "meta" / "info.json").read_text())["total_frames"] == frames
    assert (tmp_path / "X.building" / "mine.txt").read_text() == "mine" and not list(tmp_path.glob(".X.building-*")); n += 1
    shutil.copytree(sessions[1], tmp_path / "copy")
    for twice in ([sessions[0], sessions[0]], [sessions[1], tmp_path / "copy"]):
        r = run_gift("dataset", "build", *twice, "--out", tmp_path / "Y", check=False); n += 1
        assert r.returncode == 2 and "the same session" in r.stderr and not (tmp_path / "Y").exists(), r.stderr
    record("process", "a second dataset build to the same --out while the first runs; a user's X.building/; one "
           "session twice, and a copy of it", n, n, 0, "the second build refused (a lock per output); the build's "
           "scratch is its own; the dataset's counts match its data files")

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
    with fuzzing("glove frames", sum(map(len, chunks))):
        for c in chunks:
            s, others = d.feed(c)
            assert len(d.buf) <= 4096 + 300

@settings(max_examples=200, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(st.binary(min_size=16, max_size=16 * 8))
def test_fuzz_hand_firmware_frame_parser(data):
    from gift.sim.hand_emulator import HandEmulator
    from gift.sim.world import World
    e = HandEmulator(World(), realtime=False)
    with fuzzing("hand firmware frames", len(data)):
        for k in range(0, len(data) - 15, 16): e._handle(data[k:k + 16])
        assert len(e.out) < 1 << 16

@settings(max_examples=300, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(st.lists(st.binary(max_size=200), max_size=10))
def test_fuzz_feetech_packet_parser(chunks):
    from gift.sim.arm_emulator import ArmEmulator
    e = ArmEmulator(realtime=False)
    with fuzzing("Feetech packets", sum(map(len, chunks))):
        for c in chunks:
            e.rx += c; e._parse()
            assert len(e.rx) <= 260


_json_values = st.recursive(st.none() | st.booleans() | st.integers(-2 ** 70, 2 ** 70) | st.floats(allow_nan=False)
                            | st.text(max_size=8),
                            lambda kids: st.lists(kids, max_size=4) | st.dictionaries(st.text(max_size=8), kids, max_size=4),
                            max_leaves=20)
from gift.glove import GLOVE_FIELDS as _glove_keys    # the glove record's fields, declared once

@settings(max_examples=300, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(st.sampled_from(["/glove/samples", "/camera/frames", "/events", "?"]),
       st.one_of(_json_values, st.fixed_dictionaries({k: _json_values for k in _glove_keys})))
def test_fuzz_recorded_messages(topic, value):
    "Any JSON on any topic: a message the recorder could write, or a FileProblem naming it; recovery sets it aside."
    from gift.capture import valid_messages, _session
    from gift.files import FileProblem
    msgs = [(topic, 1, json.dumps(value).encode())]
    with fuzzing("recorded messages", len(msgs[0][2])):
        kept = valid_messages(msgs, "fuzz.mcap", strict=False)
        try: assert valid_messages(msgs, "fuzz.mcap") == kept
        except FileProblem as e: assert not kept and "fuzz.mcap" in str(e)
        _session(Path("."), {}, kept, True)                                  # what is kept always makes a session

@settings(max_examples=200, deadline=None, suppress_health_check=[HealthCheck.function_scoped_fixture])
@given(st.lists(st.one_of(_json_values.map(json.dumps), st.binary(max_size=30).map(lambda b: b.decode("latin-1"))),
                max_size=5))
def test_fuzz_probe_records(tmp_path, lines):
    "Any probes.jsonl: its records, or a FileProblem naming the file and the line."
    from gift.rollouts import read_probes
    from gift.files import FileProblem
    (tmp_path / "probes.jsonl").write_text("\n".join(l.replace("\n", " ") for l in lines) + "\n", errors="replace")
    with fuzzing("probe records", sum(map(len, lines))):
        try: assert all(isinstance(r["passed"], bool) for r in read_probes(tmp_path))
        except FileProblem as e: assert "probes.jsonl" in str(e)


def test_a_study_no_input_can_bend(tiny_kit, tmp_path, capsys):
    "The design enforced where data enters, impossible values excluded by declared rules, registrations that mean nothing refused."
    import dataclasses, shutil
    import pandas as pd
    from gift.cli import main
    from gift.files import FileProblem
    from gift.protocol import Protocol, check_fields, protocol_hash, read_session_key, seal_registered, load_protocol
    from gift.registration import register_protocol
    from gift.stats import analyse, write_synthetic_log
    from gift.analysis import analyse_input
    kit, ck = tiny_kit, dict(tiny_kit["checkpoints"])
    ev = tmp_path / "ev" / "protocol.json"
    # no reporting calibration: a synthetic log's forces are its logged estimate (its currents are not a hand's)
    p = register_protocol(Protocol(rollouts_per_policy=5, vision_only_rollouts=0), ev, ck, kit["retarget"], kit["deployment"])
    sha, key = protocol_hash(p), read_session_key(ev)
    # the design: 40 sealed logs for a 5-per-arm protocol, 100 CSV rows, another protocol's logs
    logs = tmp_path / "logs40"
    for k in range(1, 41): write_synthetic_log(logs, k, "S1", ["with_force", "without_force"][k % 2], 1.0 + (k % 2), seed=k, protocol_sha256=sha, key=key)
    r = analyse_input(logs, ev)
    assert (r["policies"]["with_force"]["n"], r["policies"]["without_force"]["n"], len(r["excluded"])) == (5, 5, 30), r["policies"]
    csv = tmp_path / "rows.csv"
    csv.write_text("rollout,session,policy,outcome,hold_median_n\n" + "".join(f"{k},S1,{['with_force', 'without_force'][k % 2]},held,1.5\n" for k in range(1, 101)))
    r = analyse_input(csv, ev)
    assert sum(x["n"] for x in r["policies"].values()) == 10 and len(r["excluded"]) == 90
    other = tmp_path / "other"
    for k in (1, 2): write_synthetic_log(other, k, "S1", ["with_force", "without_force"][k - 1], 1.5, seed=k, protocol_sha256="e" * 64, key=key)
    r = analyse_input(other, ev, allow_other_protocol=True)
    assert all(x["reason"].startswith("another protocol's rollout") for x in r["excluded"]) and len(r["excluded"]) == 2
    record("design", "40 sealed logs for a 5-per-arm protocol, a 100-row summary CSV, another protocol's logs under "
           "--allow-other-protocol", 3, 3, 0, "only the scheduled slots are tested; the rest excluded by a declared rule "
           "(`not scheduled`, `another protocol's rollout`), counted in the summary")
    # impossible values: a sealed log at 8 N with no limit event; CSV rows that no recording can hold
    bad = tmp_path / "bad"
    write_synthetic_log(bad, 1, "S1", "with_force", 8.0, peak_n=8.0, seed=1, protocol_sha256=sha, key=key, ceiling_n=None)
    write_synthetic_log(bad, 2, "S1", "without_force", 1.5, seed=2, protocol_sha256=sha, key=key)
    r = analyse_input(bad, ev)
    assert [x["rollout"] for x in r["excluded"]] == [1] and "above the hand's limit" in r["excluded"][0]["reason"], r["excluded"]
    head = "rollout,session,policy,outcome,hold_median_n,peak_n\n"
    for cell in ("1,S1,with_force,held,1e400,", "1,S1,with_force,held,-50,"):           # refused by the reader, by line
        csv.write_text(head + cell + "\n")
        with pytest.raises(FileProblem, match="line 2: .* is not a finite non-negative number"): analyse_input(csv, ev)
    cells = ["3,S1,with_force,held,1000000,1000000", "4,S1,with_force,held,2.0,1.5", "5,S1,with_force,held,,3",
             "6,S1,with_force,no_grasp,2.0,3"]
    csv.write_text(head + "\n".join(cells) + "\n")
    r = analyse_input(csv, ev)
    assert len(r["excluded"]) == 4 and all(x["reason"].startswith("implausible") for x in r["excluded"]), r["excluded"]
    record("values", "a sealed log at 8 N with no limit event; CSV rows at 1e400, -50 and 1,000,000 N, a hold above its "
           "peak, `held` with no grip, `no_grasp` with a 2 N grip", 7, 7, 0, "excluded as `implausible` by the declared "
           "rules, logs and CSVs alike (a CSV's non-finite or negative cell refused by line)")
    # registrations that mean nothing
    n = 0
    twin = tmp_path / "twin"
    shutil.copytree(ck["with_force"], twin, symlinks=True)
    for call, want in [
        (lambda: register_protocol(Protocol(policy_a="a", policy_b="b", vision_only_rollouts=0), tmp_path / "r1" / "p.json",
                                   {"a": ck["with_force"], "b": twin}, kit["retarget"], kit["deployment"]), "run the same policy"),
        (lambda: check_fields(Protocol(policy_b="with_force"), "p.json"), "policy_a and policy_b are the same"),
        (lambda: check_fields(Protocol(vision_only="with_force"), "p.json"), "is also a compared policy"),
        (lambda: check_fields(Protocol(name="pilot\x1b]0;pwned\x07\x1b[2J"), "p.json"), "holds a control character"),
        (lambda: seal_registered(ev, "0" * 12), "is not the receipt's")]:
        with pytest.raises(FileProblem, match=None) as e: call()
        assert want in str(e.value), (want, str(e.value)); n += 1
    rc = main(["rollout", "register", "--out", str(tmp_path / "r2" / "p.json"), "--retarget", str(kit["retarget"]),
               "--deployment-calibration", str(kit["deployment"]), "--no-probe", "--checkpoint", f"with_force={ck['with_force']}",
               "--checkpoint", f"with_force={ck['without_force']}", "--checkpoint", f"without_force={ck['without_force']}"])
    err = capsys.readouterr().err
    assert rc == 2 and "given twice" in err and not (tmp_path / "r2" / "p.json").exists(), err; n += 1
    import gift.registration as G
    real = G.create_session_key
    G.create_session_key = lambda path: (_ for _ in ()).throw(OSError(28, "No space left on device"))
    try:
        with pytest.raises(OSError): register_protocol(Protocol(), tmp_path / "r3" / "p.json", ck, kit["retarget"], kit["deployment"])
    finally: G.create_session_key = real
    assert not any((tmp_path / "r3").iterdir()); n += 1
    record("registration", "arms on one policy (a copy of it), a policy compared with itself, the floor as a compared arm, "
           "a name with terminal escapes, a wrong receipt for a sealed protocol, two `--checkpoint with_force=`, a full disk "
           "as the key is written", n, n, 0, "refused by name before anything is written; a cut-short registration leaves "
           "nothing")
    # --train values and checkpoints that ask for too much
    from gift.demo_config import DemoConfig
    from gift.checkpoints import vet_checkpoint, pretrained_dir
    for t in ({"relative_actions": "yes"}, {"lr": float("nan")}, {"kl_weight": -1.0}, {"dim_feedforward": 10 ** 9}):
        with pytest.raises(ValueError, match="--train: TrainConfig"): DemoConfig.quick(train=t)
    huge = tmp_path / "huge"
    shutil.copytree(pretrained_dir(ck["with_force"]), huge / "pretrained_model")
    cfg = json.loads((huge / "pretrained_model" / "config.json").read_text())
    cfg["dim_model"] = 10 ** 6
    (huge / "pretrained_model" / "config.json").write_text(json.dumps(cfg))
    with pytest.raises(FileProblem, match="dim_model is 1000000"): vet_checkpoint(huge)
    record("bad input", "`--train` relative_actions=yes, a NaN learning rate, a negative KL weight, a 10^9-wide layer; a "
           "checkpoint config asking for a 10^6-wide model", 5, 5, 0, "refused by the declared types and ranges before any "
           "stage runs or any model is built")

def test_damage_that_raised_a_traceback_is_one_line(tiny_kit, tmp_path):
    "A log header of the wrong types, an info.json video_path that is a number, a torn training state under resume, an oversized log."
    import shutil
    from gift.files import FileProblem
    from gift.rollout_log import MAX_LOG_BYTES, read_rollout_log
    from gift.stats import write_synthetic_log
    from gift.dataset import check_dataset
    from gift.train_config import TrainConfig
    from gift.training import train
    n = 0
    for field, bad in (("force_ceiling_n", 5.0), ("force_ceiling_n", [5.0]), ("grip_loop", [1, 2])):
        q = write_synthetic_log(tmp_path / f"h{n}", 1, "S1", "with_force", 1.5)
        lines = q.read_text().splitlines()
        lines[0] = json.dumps(json.loads(lines[0]) | {field: bad})
        q.write_text("\n".join(lines) + "\n")
        with pytest.raises(FileProblem, match=field): read_rollout_log(q)
        n += 1
    ds = tmp_path / "ds"
    shutil.copytree(tiny_kit["dataset"], ds)
    info = json.loads((ds / "meta" / "info.json").read_text())
    (ds / "meta" / "info.json").write_text(json.dumps(info | {"video_path": 5}))
    with pytest.raises(FileProblem, match="video_path is 5"): check_dataset(ds)
    n += 1
    run = tmp_path / "run"
    shutil.copytree(Path(tiny_kit["checkpoints"]["with_force"]).parent.parent, run, symlinks=True)
    last = run / "checkpoints" / "last"
    torn = last / "training_state.safetensors"
    torn.write_bytes(torn.read_bytes()[:200])
    rec = json.loads((last / "pretrained_model" / "gift_train.json").read_text())["config"]
    cfg = TrainConfig(**(rec | {"steps": rec["steps"] + 1}))
    with pytest.raises(FileProblem, match="weights or training state cannot be read"): train(cfg, run, resume=True, progress=False)
    n += 1
    big = tmp_path / "big" / "rollout-0001.jsonl"
    big.parent.mkdir()
    with open(big, "wb") as f: f.truncate(MAX_LOG_BYTES + 1)                 # sparse: its size, never its bytes
    with pytest.raises(FileProblem, match="larger than any such file"): read_rollout_log(big)
    n += 1
    record("bad files", "a log header's force_ceiling_n as a number and as one element, its grip_loop as a list; "
           "info.json's video_path as a number; a torn training_state.safetensors under --resume; a log over "
           "MAX_LOG_BYTES", n, n, 0, "each a FileProblem naming the file and field (before: a traceback or a whole "
           "read into memory)")
