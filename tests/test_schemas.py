"""Property-based tests of every artefact schema: hypothesis mutates valid files (a field deleted, replaced by any JSON
value, an unknown field added, a cell of a CSV rewritten) and each loader must either refuse the result with the kit's
one-line `FileProblem` or load it; any other exception (a traceback) fails. Valid files come from the tiny kit."""
import copy, dataclasses, json, shutil
from pathlib import Path
import pytest
from hypothesis import HealthCheck, given, settings, strategies as st
from gift.files import FileProblem, canonical_json, sha256_bytes

JSON = st.recursive(st.none() | st.booleans() | st.integers(-10**6, 10**6) | st.floats(allow_nan=False, allow_infinity=False) | st.text(max_size=8),
                    lambda kids: st.lists(kids, max_size=6) | st.dictionaries(st.text(max_size=6), kids, max_size=4), max_leaves=12)
RUNS = settings(max_examples=60, deadline=None, suppress_health_check=[HealthCheck.function_scoped_fixture, HealthCheck.too_slow])

def _paths(x, prefix=()):
    "Every place in a JSON tree: (path to it, its value)."
    yield prefix, x
    items = x.items() if isinstance(x, dict) else enumerate(x) if isinstance(x, list) else ()
    for k, v in items: yield from _paths(v, prefix + (k,))

@st.composite
def mutated(draw, doc: dict, keep=("schema", "version")):
    "A copy of `doc` with one place changed: deleted, replaced by any JSON value, or given an unknown key."
    d = copy.deepcopy(doc)
    places = [p for p, _ in _paths(d) if p and p[0] not in keep]
    path = draw(st.sampled_from(places))
    parent = d
    for k in path[:-1]: parent = parent[k]
    how = draw(st.sampled_from(["delete", "replace", "add"]))
    if how == "delete": del parent[path[-1]]
    elif how == "replace": parent[path[-1]] = draw(JSON)
    else:
        where = parent[path[-1]] if isinstance(parent[path[-1]], (dict, list)) else parent
        if isinstance(where, dict): where[draw(st.text(min_size=1, max_size=6))] = draw(JSON)
        else: where.append(draw(JSON))                                     # one item too many
    return d

def refused_or_loaded(load, path):
    "The only two acceptable answers to a malformed file."
    try: load(path)
    except FileProblem as e: assert str(e).startswith(str(path)) or str(path) in str(e), e
    # anything else propagates and fails the test

@pytest.fixture(scope="module")
def files(tiny_kit, tmp_path_factory):
    "One valid file of every artefact the kit reads."
    from gift.protocol import Protocol, freeze_protocol
    from gift.stats import write_synthetic_log
    from gift.analysis import example_dir
    from gift.demo_config import DemoConfig
    from gift.arm import load_trajectory
    d = tmp_path_factory.mktemp("valid")
    kit = tiny_kit["dir"]
    freeze_protocol(Protocol(rollouts_per_policy=2), d / "protocol.json")
    log = write_synthetic_log(d / "logs", 1, "S1", "with_force", hold_n=1.2)
    (d / "demo_config.json").write_text(json.dumps(dataclasses.asdict(DemoConfig.quick())))
    import gift
    traj = Path(gift.__file__).parent / "data" / "so101_wrist_trajectory.json"
    load_trajectory(traj)
    return dict(glove=kit / "glove.json", session=kit / "s0" / "session.json", retarget=tiny_kit["retarget"],
                force=tiny_kit["deployment"], protocol=d / "protocol.json", log=log, csv=example_dir() / "summary.csv",
                demo=d / "demo_config.json", trajectory=traj)

def _loaders():
    from gift.glove_calibration import load_glove_calibration
    from gift.capture import load_session
    from gift.retarget import load_retarget
    from gift.force import load_force_calibration
    from gift.protocol import load_protocol
    from gift.arm import load_trajectory
    from gift.demo import _read_config
    return dict(glove=load_glove_calibration, session=lambda p: load_session(p.parent), retarget=load_retarget,
                force=load_force_calibration, protocol=load_protocol, demo=_read_config, trajectory=load_trajectory)

def _rehash_protocol(d: dict) -> dict:
    "A mutated protocol with its hash recomputed, so the schema (not only the hash) is what refuses it."
    from gift.protocol import LATER_FIELDS
    body = {k: v for k, v in d.items() if k not in ("schema", "version", "sha256", "frozen_at")}
    body = {k: v for k, v in body.items() if not (k in LATER_FIELDS and LATER_FIELDS[k] == v)}
    try: d["sha256"] = sha256_bytes(canonical_json(body).encode())
    except (TypeError, ValueError): pass
    return d

@pytest.mark.parametrize("kind", ["glove", "session", "retarget", "force", "protocol", "demo", "trajectory"])
def test_malformed_json_artefacts_are_refused_or_load(files, kind, tmp_path):
    load, src = _loaders()[kind], files[kind]
    doc = json.loads(src.read_text())
    work = tmp_path / "m"; work.mkdir()
    if kind == "session":
        for f in src.parent.iterdir():
            if f.name != "session.json": (shutil.copytree if f.is_dir() else shutil.copy)(f, work / f.name)
    target = work / src.name
    load(src)                                                             # the valid file loads

    @RUNS
    @given(mutated(doc))
    def check(d):
        if kind == "protocol": d = _rehash_protocol(d)
        target.write_text(json.dumps(d))
        refused_or_loaded(load, target)
    check()

def test_targeted_bad_fields_are_refused_at_load(files, tmp_path):
    "The issue's instances, each refused when the file is read: the class behind them is the schema."
    loaders = _loaders()
    cases = [("session", ["camera_fps"], [30.0], "field 'camera_fps'"),
             ("glove", ["flex", "open", 0], "0.1", "field 'flex.open.0'"),
             ("force", ["fsr_range"], {"max_n": [1.0, 1.0, 1.0, 1.0]}, "field 'fsr_range.max_n'"),
             ("force", ["fsr_range"], [1.0, 2.0], "field 'fsr_range'"),
             ("retarget", ["anchors", 0, "actuations"], [0.0] * 6, "field 'anchors.0.actuations'")]
    for kind, path, value, says in cases:
        d = json.loads(files[kind].read_text())
        parent = d
        for k in path[:-1]: parent = parent[k]
        parent[path[-1]] = value
        work = tmp_path / kind; work.mkdir(exist_ok=True)
        if kind == "session": shutil.copy(files[kind].parent / "streams.mcap", work / "streams.mcap")
        (work / files[kind].name).write_text(json.dumps(d))
        with pytest.raises(FileProblem, match=says.replace(".", r"\.")): loaders[kind](work / files[kind].name)

@RUNS
@given(data=st.data())
def test_malformed_log_headers_are_refused_or_read(files, tmp_path, data):
    from gift.rollout_log import read_rollout_log
    lines = files["log"].read_text().splitlines()
    header = json.loads(lines[0])
    bad = data.draw(mutated(header, keep=("kind", "schema", "version")))
    q = tmp_path / "rollout-0001.jsonl"
    q.write_text("\n".join([json.dumps(bad)] + lines[1:]) + "\n")
    refused_or_loaded(read_rollout_log, q)

@RUNS
@given(data=st.data())
def test_malformed_summary_csvs_are_refused_or_read(files, tmp_path, data):
    from gift.protocol import Protocol
    from gift.stats import read_summary_csv
    rows = [r.split(",") for r in files["csv"].read_text().splitlines()]
    i = data.draw(st.integers(1, len(rows) - 1)); j = data.draw(st.integers(0, len(rows[0]) - 1))
    cell_chars = st.characters(blacklist_characters=",\n\r\"", blacklist_categories=("Cs",))  # no lone surrogates
    rows[i][j] = data.draw(st.text(alphabet=cell_chars, max_size=8))
    q = tmp_path / "summary.csv"
    q.write_text("\n".join(",".join(r) for r in rows) + "\n")
    refused_or_loaded(lambda p: read_summary_csv(p, Protocol()), q)

@RUNS
@given(data=st.data())
def test_malformed_benchmark_rows_are_refused_or_read(tmp_path, data):
    "What `gift bench` reads back from each benchmark script (`08_bench`): refused as an error row, or read."
    from gift.files import read_json_object
    from gift.schemas import BenchRowFile, validate
    row = dict(figure="x per s", ours=1.0, reference=2.0, ratio=0.5, target=">= 0.4", met=True,
               table=dict(figure="x", ours="1 s", reference="2 s", ratio=0.5, target=">= 0.4", met=True))
    q = tmp_path / "row.json"
    q.write_text(json.dumps(data.draw(mutated(row, keep=()))))
    refused_or_loaded(lambda p: validate(BenchRowFile, read_json_object(p), p, "fix the script"), q)


def _schema_default(f):
    "A pydantic field's default as the dataclass would hold it (lists as tuples), or MISSING."
    from pydantic_core import PydanticUndefined
    d = f.default
    if d is PydanticUndefined: return dataclasses.MISSING
    return tuple(d) if isinstance(d, list) else d


@pytest.mark.parametrize("pair", ["protocol", "demo"])
def test_each_config_and_its_file_schema_agree_field_by_field(pair):
    "A config's dataclass and its file schema name the same fields; where both give a default, the same one."
    from gift.schemas import schema_of
    from gift.protocol import Protocol
    from gift.demo_config import DemoConfig
    cls = Protocol if pair == "protocol" else DemoConfig
    model = schema_of(cls)
    fields = {f.name: f for f in dataclasses.fields(cls)}
    assert set(fields) == set(model.model_fields), (set(fields) ^ set(model.model_fields))
    for name, mf in model.model_fields.items():
        f, d = fields[name], _schema_default(mf)
        own = f.default if f.default is not dataclasses.MISSING else (
            f.default_factory() if f.default_factory is not dataclasses.MISSING else dataclasses.MISSING)
        own = tuple(own) if isinstance(own, list) else own
        if d is not dataclasses.MISSING and own is not dataclasses.MISSING: assert own == d, (name, own, d)
    # and the schema accepts the dataclass's own defaults
    model.model_validate(json.loads(json.dumps(dataclasses.asdict(cls()))))


def test_the_schemas_choices_are_the_kits_declarations():
    import typing
    from gift.schemas import schema_of
    from gift.protocol import Protocol
    from gift.demo_config import DemoConfig
    from gift.spec import NORMALISATIONS, WORLD_NAMES
    assert typing.get_args(schema_of(Protocol).model_fields["force_normalisation"].annotation) == NORMALISATIONS
    assert typing.get_args(schema_of(DemoConfig).model_fields["force_normalisation"].annotation) == NORMALISATIONS
    assert typing.get_args(schema_of(DemoConfig).model_fields["world"].annotation) == WORLD_NAMES


def test_a_protocol_the_previous_kit_wrote_still_loads():
    "Files written before the records were declared once load, with their hashes: one with later fields, one without."
    from gift.analysis import example_dir
    from gift.protocol import load_protocol, protocol_hash
    old = Path(__file__).parent / "data" / "protocol-v1-before-records.json"    # frozen by the kit at 33348be
    p = load_protocol(old)
    assert protocol_hash(p) == json.loads(old.read_text())["sha256"]
    assert (p.policy_a, p.verdict_tests, p.object_conditions, p.grip_loop["kp"]) == \
        ("force_target", ("target_deviation", "slope"), {"soft": 0.5, "stiff": 2.0}, 0.01)
    first = load_protocol(example_dir() / "protocol.json")                        # a version-1 file of the first kind
    assert first.limit_stops == "rerun" and first.verdict_tests == () and first.grip_loop is None
