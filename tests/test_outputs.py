"""The output rule, for every command line output: a command writes only what it creates for this run or owns, never
through a link, never over its inputs. The commands are found by walking `gift`'s own parser, so an output argument
added later without a case here fails this test."""
import argparse, json, os
from pathlib import Path
import pytest
from gift.cli import _parser, main

OUTPUT_DESTS = ("out", "json_out", "logs")
MINE = b"a user's own bytes\n"

def _outputs():
    "Every (command, output destination) of the parser: `gift stats --json` is ('stats', 'json_out')."
    found = []
    def walk(p, path):
        for a in p._actions:
            if isinstance(a, argparse._SubParsersAction):
                for name, sp in a.choices.items(): walk(sp, path + [name])
            elif a.dest in OUTPUT_DESTS: found.append((" ".join(path), a.dest))
    walk(_parser(), [])
    return sorted(found)

@pytest.fixture(scope="module")
def evaluation(tmp_path_factory):
    "A frozen, sealed protocol and one sealed log: enough for the commands to reach their output."
    from gift.protocol import Protocol, create_session_key, freeze_protocol, protocol_hash, read_session_key
    from gift.stats import write_synthetic_log
    d = tmp_path_factory.mktemp("ev")
    p = freeze_protocol(Protocol(rollouts_per_policy=1, vision_only_rollouts=0), d / "p.json")
    create_session_key(d / "p.json")
    for k, pol in ((1, "with_force"), (2, "without_force")):
        write_synthetic_log(d / "logs", k, "S1", pol, hold_n=1.5, protocol_sha256=protocol_hash(p), seed=k,
                            key=read_session_key(d / "p.json"))
    return d

# each output's command line, with {out} where the output goes; "file" or "folder": what the output is
CASES = {
    ("stats", "json_out"): ("file", "stats {ev}/logs --protocol {ev}/p.json --json {out}"),
    ("stats", "out"): ("folder", "stats {ev}/logs --protocol {ev}/p.json --out {out}"),
    ("dataset build", "out"): ("folder", "dataset build {ev}/no-session --out {out}"),
    ("train run", "out"): ("folder", "train run --dataset {ev}/no-dataset --out {out} --small --steps 1"),
    ("train probe", "json_out"): ("file", "train probe {ev}/no-checkpoint --dataset {ev}/no-dataset --json {out}"),
    ("demo", "out"): ("folder", "demo --quick --out {out}"),
    ("bench", "json_out"): ("file", "bench --quick --only bench_stats --json {out}"),
    ("rollout register", "out"): ("file", "rollout register --out {out} --checkpoint with_force={ev}/x "
                                          "--retarget {ev}/x --deployment-calibration {ev}/x --no-probe"),
    ("rollout run", "logs"): ("folder", "rollout run --protocol {ev}/p.json --logs {out} --emulated"),
    ("rollout status", "logs"): ("read", "rollout status --protocol {ev}/p.json --logs {out}"),
    ("rollout plan", "out"): ("file", "rollout plan --pilot {ev}/logs --protocol {ev}/p.json --reps 100 --out {out}"),
    ("seeds", "out"): ("folder", "seeds {ev}/no-run --out {out}"),
}

def test_every_output_argument_has_a_case():
    assert _outputs() == sorted(CASES), "an output argument without a case here: add it to CASES"

def _run(capsys, line: str, ev: Path, out: Path):
    rc = main(line.format(ev=ev, out=out).split())
    err = capsys.readouterr().err.strip()
    return rc, err

def _user_targets(tmp_path: Path, kind: str) -> dict:
    "Outputs a command must refuse, each with the user's file whose bytes must survive."
    mine = tmp_path / ("mine.json" if kind == "file" else "mine.bin")
    mine.write_bytes(MINE)
    link = tmp_path / ("link.json" if kind == "file" else "link")
    if kind == "file":
        link.symlink_to(mine)
        return {"an existing file of the user's": (mine, mine), "a link to the user's file": (link, mine)}
    folder = tmp_path / "theirs"
    folder.mkdir()
    (folder / "ablation.png").write_bytes(MINE)             # a name the figures would take
    (folder / "ablation_table.md").write_bytes(MINE)
    link.symlink_to(folder)
    return {"a folder holding the user's files": (folder, folder / "ablation.png"),
            "a link to a folder": (link, folder / "ablation_table.md")}

@pytest.mark.parametrize("case", sorted(k for k, v in CASES.items() if v[0] != "read"), ids=" ".join)
def test_outputs_never_replace_a_users_file(case, evaluation, tmp_path, capsys):
    kind, line = CASES[case]
    for what, (target, victim) in _user_targets(tmp_path, kind).items():
        if case == ("rollout run", "logs") and "link" not in what: continue    # a log folder may hold other files
        around = sorted(victim.parent.iterdir())
        rc, err = _run(capsys, line, evaluation, target)
        assert rc == 2, (case, what, rc, err)
        assert len(err.splitlines()) == 1 and str(target) in err, (case, what, err)
        assert victim.read_bytes() == MINE, (case, what)
        assert sorted(victim.parent.iterdir()) == around, (case, what, "wrote beside the user's file")

def test_outputs_never_replace_their_inputs(evaluation, capsys):
    ev = evaluation
    before = {q: q.read_bytes() for q in (ev / "p.json", ev / "p.key", ev / "logs" / "rollout-0001.jsonl")}
    for q in before:
        rc, err = _run(capsys, CASES[("stats", "json_out")][1], ev, q)
        assert rc == 2 and len(err.splitlines()) == 1, err
    rc, err = _run(capsys, CASES[("rollout register", "out")][1], ev, ev / "p.json")
    assert rc == 2 and "already frozen" in err, err
    assert all(q.read_bytes() == b for q, b in before.items())

def test_stats_out_replaces_only_its_own_figures(evaluation, tmp_path, capsys):
    out = tmp_path / "figures"
    for _ in range(2):                                       # the second run replaces what the first wrote
        rc, err = _run(capsys, CASES[("stats", "out")][1], evaluation, out)
        assert rc == 0, err
    (out / "ablation_table.md").write_text("edited by hand\n")
    rc, err = _run(capsys, CASES[("stats", "out")][1], evaluation, out)
    assert rc == 2 and "changed since" in err, err
    assert (out / "ablation_table.md").read_text() == "edited by hand\n"
