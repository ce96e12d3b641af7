"""The walls of the design: cheap imports, no hardware at import time, an analysis free of torch and LeRobot, the simulated
lab reached only by its faces, and the hardware facts defined once."""
import ast, json, subprocess, sys
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
GIFT = ROOT / "gift"
HEAVY = ("torch", "lerobot", "serial", "scservo_sdk", "aero_open_sdk", "cv2", "torchvision")
SIM_FACES = ("gift.sim", "gift.demo", "gift.demo_config", "gift.demo_report", "gift.cli", "gift.cli_rollout", "gift.cli_lab", "gift.testing")  # the only modules that may import gift.sim
DEPLOYMENT = ("gift.capture", "gift.dataset", "gift.retarget", "gift.force", "gift.train_config", "gift.policy", "gift.training", "gift.checkpoints",
              "gift.probe", "gift.features", "gift.train_panel", "gift.runner", "gift.rig", "gift.registration", "gift.rollouts", "gift.dose",
              "gift.stats", "gift.analysis", "gift.hand", "gift.arm", "gift.camera", "gift.glove", "gift.glove_calibration")

def modules_after(stmt) -> set:
    "Every module a fresh interpreter holds after running `stmt`."
    code = f"import sys; {stmt}; print(__import__('json').dumps(sorted(sys.modules)))"
    return set(json.loads(subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True).stdout))

def imported_after(stmt): return {m.split(".")[0] for m in modules_after(stmt)}
def gift_modules_imported_after(stmt): return {m for m in modules_after(stmt) if m.startswith("gift")}

def module_name(py: Path, root: Path = ROOT) -> str:
    parts = py.relative_to(root).with_suffix("").parts
    return ".".join(parts[:-1] if parts[-1] == "__init__" else parts)

def imports_of(py: Path, root: Path = ROOT):
    "Every module `py` imports, at any depth (function bodies too), relative imports resolved; with line numbers."
    name = module_name(py, root)
    package = name if py.name == "__init__.py" else name.rpartition(".")[0]
    for node in ast.walk(ast.parse(py.read_text(), str(py))):
        if isinstance(node, ast.Import):
            for a in node.names: yield a.name, node.lineno
        elif isinstance(node, ast.ImportFrom):
            base = package.split(".")[:len(package.split(".")) - node.level + 1] if node.level else []
            mod = ".".join(base + ([node.module] if node.module else []))
            yield mod, node.lineno
            for a in node.names: yield f"{mod}.{a.name}", node.lineno     # `from gift import sim`
        elif isinstance(node, ast.Call) and getattr(node.func, "attr", getattr(node.func, "id", "")) in ("import_module", "__import__"):
            if node.args and isinstance(node.args[0], ast.Constant) and isinstance(node.args[0].value, str):
                yield node.args[0].value, node.lineno

def test_imports_of_resolves_relative_and_nested(tmp_path):
    "The wall's own check: a relative import inside a function body of a subpackage is seen and resolved."
    pkg = tmp_path / "gift" / "lerobot"; pkg.mkdir(parents=True)
    f = pkg / "x.py"
    f.write_text("def f():\n    from ..sim import world\n    import importlib; importlib.import_module('gift.sim.lab')\n")
    mods = {m for m, _ in imports_of(f, tmp_path)}
    assert {"gift.sim", "gift.sim.world", "gift.sim.lab"} <= mods, mods

def test_only_the_faces_import_the_simulated_lab():
    "Nothing outside gift/sim/, gift/demo.py, gift/cli.py and gift/testing.py imports gift.sim, at module level or inside a function."
    bad = []
    for py in sorted(GIFT.rglob("*.py")):
        name = module_name(py)
        if name == "gift._modidx" or any(name == f or name.startswith(f + ".") for f in SIM_FACES): continue
        bad += [f"{py.relative_to(ROOT)}:{line} imports {mod}" for mod, line in imports_of(py)
                if mod == "gift.sim" or mod.startswith("gift.sim.")]
    assert not bad, "the deployment path must not reach the simulated lab:\n" + "\n".join(bad)

def test_the_deployment_path_loads_no_simulation():
    mods = gift_modules_imported_after("import " + ", ".join(DEPLOYMENT + ("gift.lerobot.gift_aero_so101", "gift.lerobot.gift_glove",
                                                                          "gift.lerobot.teleop")))
    assert not {m for m in mods if m.startswith("gift.sim")}, mods

def assigned_names(targets):
    "The names an assignment binds (not the subscripts or attributes it writes into)."
    for t in targets:
        if isinstance(t, ast.Name): yield t.id
        elif isinstance(t, (ast.Tuple, ast.List)): yield from assigned_names(t.elts)
        elif isinstance(t, ast.Starred): yield from assigned_names([t.value])

def test_hardware_facts_are_defined_once():
    "Every name of gift.spec is assigned in gift/spec.py only; the actuator limits appear nowhere else as literals."
    spec = ast.parse((GIFT / "spec.py").read_text())
    names = {t.id for n in spec.body if isinstance(n, ast.Assign) for t in n.targets
             if isinstance(t, ast.Name) and not t.id.startswith("__")}
    assert {"ACTUATORS", "ACT_LO", "ACT_HI", "FINGERS", "STATE_NAMES", "CURRENT_LSB_MA", "TENDON_OF_FINGER"} <= names
    again = []
    for py in sorted(GIFT.rglob("*.py")):
        if py.name in ("spec.py", "_modidx.py"): continue
        text = py.read_text()
        for node in ast.walk(ast.parse(text)):
            targets = node.targets if isinstance(node, ast.Assign) else [node.target] if isinstance(node, ast.AnnAssign) else []
            for n in assigned_names(targets):
                if n in names: again.append(f"{py.relative_to(ROOT)}:{node.lineno} {n}")
        if "288.1603" in text or "-15.2789" in text: again.append(f"{py.relative_to(ROOT)}: the actuator limits as literals")
    assert not again, "import these from gift.spec instead:\n" + "\n".join(again)

COUNTS = (5, 7, 13)            # fingers (and arm joints), actuators, state dims: gift.spec's N_FINGERS, N_ACTUATORS, STATE_DIM
SHAPERS = {"range", "reshape", "zeros", "ones", "full", "empty", "broadcast_to", "eye", "resize"}

def _is_count(node) -> bool: return isinstance(node, ast.Constant) and type(node.value) is int and node.value in COUNTS

def bare_counts(source: str):
    "Line numbers where a bare 5, 7 or 13 sizes something: range(), an array's shape, `[x] * n`, `len(v) == n`."
    for node in ast.walk(ast.parse(source)):
        if isinstance(node, ast.Call):
            f = node.func
            name = f.id if isinstance(f, ast.Name) else f.attr if isinstance(f, ast.Attribute) else None
            if name in SHAPERS:
                yield from (c.lineno for a in node.args for c in ast.walk(a) if _is_count(c))
        elif isinstance(node, ast.Compare):
            sides = [node.left, *node.comparators]
            for side in sides:
                if isinstance(side, ast.Tuple): yield from (c.lineno for c in side.elts if _is_count(c))
                sized = any(isinstance(o, ast.Call) and getattr(o.func, "id", None) == "len"
                            or isinstance(o, ast.Attribute) and o.attr in ("size", "ndim") for o in sides if o is not side)
                if _is_count(side) and sized: yield side.lineno
        elif isinstance(node, ast.BinOp) and isinstance(node.op, ast.Mult):
            if isinstance(node.left, ast.List) and _is_count(node.right): yield node.lineno

def test_counts_are_named_not_bare():
    "A count of fingers, actuators, arm joints or state dims is gift.spec's name (N_FINGERS ...), never a bare 5/7/13."
    bare = [f"{py.relative_to(ROOT)}:{ln}" for py in sorted(GIFT.rglob("*.py")) if py.name not in ("spec.py", "_modidx.py")
            for ln in sorted(set(bare_counts(py.read_text())))]
    assert not bare, "use gift.spec's N_FINGERS, N_ACTUATORS, N_ARM_JOINTS or STATE_DIM at:\n" + "\n".join(bare)

def test_the_count_check_sees_a_bare_count():
    src = "for f in range(5): pass\nx = np.zeros(7)\ny = [0.0] * 5\nok = a.shape == (13,)\nz = len(v) != 5\nfine = range(3)\n"
    assert sorted(set(bare_counts(src))) == [1, 2, 3, 4, 5]

def test_import_gift_is_cheap():
    mods = imported_after("import gift")
    assert not mods & set(HEAVY + ("numpy", "pandas", "scipy", "matplotlib")), mods

def test_cli_help_imports_no_stage():
    mods = imported_after("import gift.cli")
    assert not mods & set(HEAVY + ("pandas", "scipy", "matplotlib")), mods

def test_analysis_runs_without_torch_lerobot_or_devices():
    mods = imported_after("import gift.stats, gift.figures, gift.protocol, gift.rollout_log")
    assert not mods & set(HEAVY), mods & set(HEAVY)

def test_lerobot_discovery_imports_only_the_devices():
    "LeRobot's --*.discover_packages_path=gift.lerobot imports gift.lerobot's modules: no simulation, no other stage, no thread."
    code = ("import importlib, pkgutil, threading, sys, json, gift.lerobot as p; "
            "[importlib.import_module(m.name) for m in pkgutil.iter_modules(p.__path__, 'gift.lerobot.')]; "
            "print(json.dumps([threading.active_count(), sorted(m for m in sys.modules if m.startswith('gift'))]))")
    threads, mods = json.loads(subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True).stdout)
    assert threads == 1, threads
    assert {"gift.lerobot.gift_aero_so101", "gift.lerobot.gift_glove"} <= set(mods), mods
    assert not {m for m in mods if m.startswith("gift.sim")} | ({"gift.policy", "gift.rollouts", "gift.stats", "gift.demo"} & set(mods)), mods

def test_no_module_touches_hardware_on_import():
    "Importing every gift module (sim included) starts no thread and opens no port."
    code = ("import importlib, pkgutil, threading, gift; "
            "[importlib.import_module(m.name) for m in pkgutil.walk_packages(gift.__path__, 'gift.')]; print(threading.active_count())")
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True).stdout
    assert out.strip() == "1", out

# The layers, lowest first: a module may import its own layer and those below it, never one above. The README's
# architecture diagram is drawn from this table (`python tests/test_walls.py` prints it) and checked against it.
LAYERS = (
    ("foundation", "gift gift.spec gift.files gift.schemas gift.panel",
     "the hardware facts, artefact I/O (FileProblem, atomic writes, hashes), the file schemas, the panels' frame"),
    ("drivers", "gift.glove_protocol gift.glove gift.hand gift.arm gift.camera",
     "one class per device, over the real transport"),
    ("stages", "gift.lerobot.steps gift.glove_calibration gift.capture gift.dataset gift.retarget gift.force gift.train_config gift.policy gift.training gift.checkpoints "
     "gift.features gift.probe gift.runner gift.grip gift.train_panel "
     "gift.protocol gift.rollout_log gift.rig gift.registration gift.rollouts gift.design gift.dose gift.stats gift.analysis gift.seeds gift.plan gift.figures",
     "a lab's deployment path and its analysis: no simulation in it"),
    ("lerobot", "gift.lerobot gift.lerobot.config_gift_aero_so101 gift.lerobot.config_gift_glove "
     "gift.lerobot.gift_aero_so101 gift.lerobot.gift_glove gift.lerobot.teleop",
     "LeRobot's Robot and Teleoperator plugins, their configs, teleop"),
    ("sim", "gift.sim gift.sim.world gift.sim.ptylink gift.sim.glove_emulator gift.sim.hand_emulator "
     "gift.sim.arm_emulator gift.sim.camera gift.sim.lab gift.sim.operator",
     "the simulated lab: physics, wire-level emulators, pty links, the lab, the emulated operator"),
    ("faces", "gift.demo_config gift.demo_report gift.demo gift.cli_registry gift.cli gift.cli_rollout gift.cli_lab gift.bench gift.testing",
     "the command line, the demo, the benchmark suite, the test helpers"),
)
LAYER_OF = {m: k for k, (_, mods, _) in enumerate(LAYERS) for m in mods.split()}

def gift_module_of(mod: str):
    "The gift module an import names (`gift.sim.world.WorldParams` -> gift.sim.world), or None."
    parts = mod.split(".")
    while parts:
        p = ROOT.joinpath(*parts)
        if p.with_suffix(".py").exists() or (p / "__init__.py").exists(): return ".".join(parts)
        parts = parts[:-1]
    return None

def import_graph() -> dict:
    "Each gift module -> the gift modules it imports (any depth, function bodies too)."
    graph = {}
    for py in sorted(GIFT.rglob("*.py")):
        name = module_name(py)
        if name == "gift._modidx": continue
        deps = {gift_module_of(m) for m, _ in imports_of(py) if m == "gift" or m.startswith("gift.")}
        graph[name] = sorted(d for d in deps if d and d != name)
    return graph

def _module_list(mods: list) -> str:
    "gift.spec gift.sim gift.sim.world -> `gift/spec.py  gift/sim/: world` (the files a maintainer opens)."
    groups = {}
    for m in mods:
        parts = m.split(".")
        is_pkg = (ROOT.joinpath(*parts) / "__init__.py").exists()
        if len(parts) == 1: groups.setdefault("", []).append("gift/__init__.py")
        elif len(parts) == 2 and not is_pkg: groups.setdefault("", []).append(f"gift/{parts[1]}.py")
        elif is_pkg: groups.setdefault("/".join(parts) + "/:", [])
        else: groups.setdefault("/".join(parts[:-1]) + "/:", []).append(parts[-1])
    return "  ".join(" ".join(([k] if k else []) + v) for k, v in groups.items())

def diagram() -> str:
    "The README's architecture block: the layers top down, each with its modules and what it may import."
    import textwrap
    lines = []
    for k in reversed(range(len(LAYERS))):
        name, mods, what = LAYERS[k]
        below = ", ".join(n for n, _, _ in reversed(LAYERS[:k]))
        lines.append(f"{name:<11} {what}")
        wrapped = textwrap.wrap(_module_list(mods.split()), 104, break_on_hyphens=False)
        lines += [f"{'':<11} {w}" for w in wrapped]
        lines.append(f"{'':<11} may import: its own layer" + (f", {below}" if below else ""))
        lines.append(f"{'':<11} notebooks: nbs/{name}/" + (" (the seven procedures: nbs/, on top)" if name == "stages" else ""))
        lines.append("")
    return "\n".join(lines[:-1])

def test_every_module_has_a_layer():
    "A new module is placed in LAYERS (and so in the README's diagram) before it lands."
    missing = sorted(set(import_graph()) - set(LAYER_OF))
    assert not missing, f"place these in tests/test_walls.py LAYERS: {missing}"

def test_no_module_imports_a_layer_above_it():
    bad = [f"{m} ({LAYERS[LAYER_OF[m]][0]}) imports {d} ({LAYERS[LAYER_OF[d]][0]})"
           for m, deps in import_graph().items() for d in deps if m in LAYER_OF and d in LAYER_OF and LAYER_OF[d] > LAYER_OF[m]]
    assert not bad, "an import reaches up a layer:\n" + "\n".join(bad)

def test_the_layer_check_sees_an_upward_import(tmp_path):
    "The wall's own check: a driver that imports a stage is named."
    graph = {"gift.hand": ["gift.rollouts"], "gift.rollouts": ["gift.hand"]}
    up = [(m, d) for m, ds in graph.items() for d in ds if LAYER_OF[d] > LAYER_OF[m]]
    assert up == [("gift.hand", "gift.rollouts")]

def test_readme_diagram_is_drawn_from_the_layers():
    "index.ipynb (and so README.md) shows exactly `diagram()`: regenerate it with `python tests/test_walls.py`."
    nb = json.loads((ROOT / "nbs" / "index.ipynb").read_text())
    text = "\n".join("".join(c["source"]) for c in nb["cells"] if c["cell_type"] == "markdown")
    assert "```\n" + diagram() + "\n```" in text, (
        "the README's architecture diagram is not the one tests/test_walls.py draws from LAYERS: "
        "paste the output of `python tests/test_walls.py` into nbs/index.ipynb and run `python scripts/docs.py readme`"
    )

if __name__ == "__main__":
    print(diagram())


def import_cycles(graph: dict) -> list:
    "Every cycle of the import graph (Tarjan's strongly connected components of more than one module, or a self-loop)."
    index, low, stack, on, out, k = {}, {}, [], set(), [], [0]
    def visit(v):
        index[v] = low[v] = k[0]
        k[0] += 1
        stack.append(v)
        on.add(v)
        for w in graph.get(v, ()):
            if w not in index:
                visit(w)
                low[v] = min(low[v], low[w])
            elif w in on: low[v] = min(low[v], index[w])
        if low[v] == index[v]:
            comp = []
            while True:
                w = stack.pop()
                on.discard(w)
                comp.append(w)
                if w == v: break
            if len(comp) > 1 or v in graph.get(v, ()): out.append(sorted(comp))
    for v in sorted(graph):
        if v not in index: visit(v)
    return out

def test_no_import_circle():
    "No gift module imports, at any depth (function bodies too), a module that imports it back."
    assert import_cycles(import_graph()) == []

def test_the_circle_check_sees_a_circle():
    assert import_cycles({"a": ["b"], "b": ["c"], "c": ["a"], "d": ["a"]}) == [["a", "b", "c"]]
    assert import_cycles({"a": ["b"], "b": []}) == []


MODULE_LINES_AT_MOST = 600     # a module a reader holds in mind; a bigger one is two concepts: split its notebook
PATCHES_AT_MOST = 30           # a class's core methods live in the class; @patch only where a method earns its own prose

def test_no_module_is_over_its_line_budget():
    long = {str(py.relative_to(ROOT)): n for py in sorted(GIFT.rglob("*.py")) if py.name != "_modidx.py"
            if (n := len(py.read_text().splitlines())) > MODULE_LINES_AT_MOST}
    assert long == {}, f"modules over {MODULE_LINES_AT_MOST} lines (split the notebook by concept): {long}"

def patched_methods(source: str) -> int:
    "Functions decorated with fastcore's `@patch` (or `@patch(...)`) in `source`."
    tree = ast.parse(source)
    is_patch = lambda d: (isinstance(d, ast.Name) and d.id == "patch") or \
        (isinstance(d, ast.Call) and getattr(d.func, "id", "") == "patch")
    return sum(any(is_patch(d) for d in n.decorator_list) for n in ast.walk(tree) if isinstance(n, ast.FunctionDef))

def test_patches_stay_few():
    n = sum(patched_methods(py.read_text()) for py in GIFT.rglob("*.py"))
    assert n <= PATCHES_AT_MOST, f"{n} @patch methods (at most {PATCHES_AT_MOST}): move a class's core methods into it"

def test_the_patch_count_sees_a_patch():
    assert patched_methods("@patch\ndef f(self: A): pass\n@patch(as_prop=True)\ndef g(self: A): pass\ndef h(): pass") == 2


def private_imports(py: Path) -> list:
    "`from gift... import _name` in `py`: a private name used outside the module that defines it."
    out = []
    for node in ast.walk(ast.parse(py.read_text())):
        if isinstance(node, ast.ImportFrom) and (node.level or (node.module or "").startswith("gift")):
            out += [f"{py.relative_to(ROOT)}:{node.lineno} {a.name}" for a in node.names
                    if a.name.startswith("_") and not a.name.startswith("__")]
    return out

def test_no_private_name_crosses_a_module():
    "A name another module needs is public (no `_`): its module's API, documented with it."
    assert [x for py in sorted(GIFT.rglob("*.py")) if py.name != "_modidx.py" for x in private_imports(py)] == []


def _classes():
    "Every class defined in a gift module: (pydantic models, dataclasses)."
    import importlib, inspect, pkgutil, dataclasses, gift
    from pydantic import BaseModel
    models, records = [], []
    for m in pkgutil.walk_packages(gift.__path__, "gift."):
        mod = importlib.import_module(m.name)
        for obj in vars(mod).values():
            if not inspect.isclass(obj) or obj.__module__ != mod.__name__: continue
            if issubclass(obj, BaseModel): models.append(obj)
            elif dataclasses.is_dataclass(obj): records.append(obj)
    return models, records

def second_declarations(models, records) -> list:
    "(model, dataclass) pairs that write the same fields twice: a file model restating a dataclass by hand."
    import dataclasses
    from gift.schemas import is_record, schema_of
    derived = tuple(schema_of(c) for c in records if is_record(c))
    twins = []
    for m in models:
        if issubclass(m, derived): continue                     # a record's schema (or its file, around it)
        mf = set(m.model_fields)
        for c in records:
            common = mf & {f.name for f in dataclasses.fields(c)}
            if len(common) >= 2 and len(common) >= 0.8 * min(len(mf), len(dataclasses.fields(c))):
                twins.append((m.__name__, c.__name__, sorted(common)))
    return twins

def test_each_record_is_declared_once():
    "No file model restates a dataclass's fields: a record's file schema is derived from its declaration (`schema_of`)."
    models, records = _classes()
    assert second_declarations(models, records) == []

def test_the_record_check_sees_a_second_declaration():
    import dataclasses
    from pydantic import BaseModel
    @dataclasses.dataclass
    class Cal:
        a: float
        b: float
        c: float = 0.0
    class CalFile(BaseModel):
        a: float
        b: float
        c: float = 0.0
    assert [t[:2] for t in second_declarations([CalFile], [Cal])] == [("CalFile", "Cal")]


# the card's seven procedures, on top of nbs/ with the pages; every other notebook in its module's layer's folder
PROCEDURES = ("00_glove_calibration", "01_capture", "02_retarget_fit", "03_free_space_baseline", "04_train_act",
              "05_rollouts", "06_stats")

def test_notebooks_live_in_their_layers_folder():
    "nbs/<layer>/ holds the notebooks of that layer's modules; nbs/ the seven procedures and the pages."
    import re
    misplaced = []
    for nb in sorted((ROOT / "nbs").rglob("*.ipynb")):
        if ".ipynb_checkpoints" in nb.parts: continue
        first = "".join(json.loads(nb.read_text())["cells"][0]["source"])
        m = re.match(r"#\| default_exp (\S+)", first)
        where = nb.parent.relative_to(ROOT / "nbs").as_posix()
        if m is None or nb.stem in PROCEDURES: want = "."
        else: want = LAYERS[LAYER_OF["gift." + m.group(1)]][0]
        if where != want: misplaced.append(f"nbs/{where}/{nb.name} belongs in nbs/{want}/")
    assert misplaced == [], misplaced
