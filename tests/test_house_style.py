"""The nbdev house style, checked on every notebook: the opening (`#| default_exp`, a title, a one-line summary), no `;`
joining statements, no code line over 120 characters, and every exported cell followed
by its test or example before the next exported cell, unless the markdown right after it says where it is tested
(`*Tested below*`, `*Tested in `FILE`*`), which is checked: a later test cell (or FILE) must use what it defines."""

import ast, io, json, re, tokenize
from pathlib import Path
from whole_notebooks import all_notebooks, notebook

ROOT = Path(__file__).resolve().parents[1]
NOTEBOOKS = all_notebooks()
# the prose pages of the docs site (no module): the landing page, the results, the notebooks one by one
PAGES = ("index.ipynb", "results.ipynb", "notebooks.ipynb")
MODULES = [p for p in NOTEBOOKS if p.name not in PAGES]
LONG_LINES_AT_MOST = 0  # 616 when #18 was filed; scripts/wrap_long_lines.py wraps most, AST unchanged
UNTESTED_EXPORTS_AT_MOST = 0  # of the exported cells (152 at the start of this wave)
# exported cells whose test is further down (a panel or LeRobot device built once all its methods exist) or elsewhere
EXPLAINED_EXPORTS_AT_MOST = 15


def cells(p: Path) -> list:
    return json.loads(p.read_text())["cells"]


def src(c) -> str:
    return "".join(c["source"])


def test_every_notebook_opens_with_its_module_title_and_summary():
    for p in MODULES:
        c = cells(p)
        assert src(c[0]).startswith("#| default_exp "), f"{p.name}: the first cell is not #| default_exp"
        head = src(c[1])
        assert head.startswith("# ") and "\n> " in head, f"{p.name}: the second cell is not '# Title' and '> summary'"


def without_magics(code: str) -> str:
    "A cell's code with its IPython magic and shell lines (`%`, `!`) commented out, so Python can parse it."
    return "\n".join("#" + l if l.lstrip().startswith(("%", "!")) else l for l in code.split("\n"))


def semicolon_joins(code: str) -> int:
    "Statements joined by `;` (the token, not a `;` inside a string or comment)."
    lines = without_magics(code)
    try:
        toks = list(tokenize.generate_tokens(io.StringIO(lines).readline))
    except (tokenize.TokenError, SyntaxError):
        return 0
    return sum(t.type == tokenize.OP and t.string == ";" for t in toks)


def test_no_semicolons_join_statements():
    bad = [
        f"{p.name} cell {i}"
        for p in NOTEBOOKS
        for i, c in enumerate(cells(p))
        if c["cell_type"] == "code" and semicolon_joins(src(c))
    ]
    assert bad == []


def test_semicolon_check_sees_a_join():
    assert semicolon_joins("a = 1; b = 2") == 1 and semicolon_joins("s = 'a;b'  # c; d") == 0


def test_long_lines_do_not_grow():
    n = sum(
        len(l.rstrip("\n")) > 120 for p in NOTEBOOKS for c in cells(p) if c["cell_type"] == "code" for l in c["source"]
    )
    assert n <= LONG_LINES_AT_MOST, (
        f"{n} code lines over 120 characters (at most {LONG_LINES_AT_MOST}): wrap the new ones"
    )


# a markdown cell right after an exported cell that says where its test is, and so why none follows it
REASON = re.compile(r"^\*Tested (below|in )")


def defined_names(code: str) -> set:
    "Top-level classes and functions a cell defines; for a `@patch` method, the class it patches."
    try: tree = ast.parse(without_magics(code))
    except SyntaxError: return set()
    out = set()
    for n in tree.body:
        if isinstance(n, (ast.ClassDef, ast.FunctionDef, ast.AsyncFunctionDef)): out.add(n.name)
        if isinstance(n, (ast.FunctionDef, ast.AsyncFunctionDef)) and n.args.args and n.args.args[0].annotation is not None:
            out.add(ast.unparse(n.args.args[0].annotation))
    return out


def export_sites(cs: list) -> list:
    "Per exported cell: its source, the markdown up to the next code cell, that cell (None: none), the test cells after."
    out = []
    for i, c in enumerate(cs):
        if c["cell_type"] != "code" or not src(c).startswith("#| export"): continue
        j = i + 1
        while j < len(cs) and cs[j]["cell_type"] != "code": j += 1
        prose = [src(x) for x in cs[i + 1:j]]
        later = [src(x) for x in cs[j:] if x["cell_type"] == "code" and not src(x).startswith("#| export")]
        out.append((src(c), prose, src(cs[j]) if j < len(cs) else None, later))
    return out


def untested_exports(cs: list) -> int:
    "Exported cells whose next code cell is another exported cell (or none), with no stated reason: no test after them."
    return sum(
        (nxt is None or nxt.startswith("#| export")) and not any(REASON.match(m) for m in prose)
        for _, prose, nxt, _ in export_sites(cs)
    )


def explained_exports(p: Path) -> list:
    "(cell's names, the reason, whether it holds) for each exported cell whose test is elsewhere, said in the prose."
    out = []
    for code, prose, nxt, later in export_sites(cells(p)):
        if nxt is not None and not nxt.startswith("#| export"): continue
        why = next((m for m in prose if REASON.match(m)), None)
        if why is None: continue
        names = defined_names(code)
        if why.startswith("*Tested below"): where = later
        else: where = [(ROOT / q).read_text() if (ROOT / q).is_file() else "" for q in re.findall(r"`([^`]+)`", why.split("*", 2)[1])]
        holds = bool(where) and all(where) and any(re.search(rf"\b{re.escape(n)}\b", w) for n in names for w in where)
        out.append((sorted(names), why.split("\n")[0][:80], holds))
    return out


def test_exported_cells_untested_do_not_grow():
    n = sum(untested_exports(cells(p)) for p in MODULES)
    assert n <= UNTESTED_EXPORTS_AT_MOST, (
        f"{n} exported cells are followed by another exported cell (at most {UNTESTED_EXPORTS_AT_MOST}): "
        "put each new definition's test or example right after it, or say where it is tested ('*Tested below*: why')"
    )


def test_a_stated_reason_holds():
    "'*Tested below*' needs a later test cell of the notebook that uses what the cell defines; '*Tested in `F`*' needs F to."
    found = [(p.name, *e) for p in MODULES for e in explained_exports(p)]
    assert [f for f in found if not f[-1]] == []
    assert len(found) <= EXPLAINED_EXPORTS_AT_MOST, f"{len(found)} exported cells tested elsewhere: {found}"


def test_untested_exports_counts_what_it_should():
    mk = lambda kind, s: {"cell_type": kind, "source": [s]}
    cs = [
        mk("code", "#| export\ndef f(): pass"),
        mk("markdown", "why"),
        mk("code", "#| export\ndef g(): pass"),
        mk("code", "test_eq(g(), None)"),
    ]
    assert untested_exports(cs) == 1
    why = mk("markdown", "*Tested below, as a whole*: built once its methods exist.")
    assert untested_exports([cs[0], why, *cs[2:]]) == 0


def test_a_stated_reason_is_checked(tmp_path):
    mk = lambda kind, s: {"cell_type": kind, "source": [s]}
    nb = lambda cs: json.dumps(dict(cells=cs))
    body = [mk("code", "#| export\nclass P: pass"), mk("markdown", "*Tested below*: its methods follow."),
            mk("code", "#| export\n@patch\ndef go(self: P): pass")]
    (tmp_path / "a.ipynb").write_text(nb(body + [mk("code", "P().go()")]))
    (tmp_path / "b.ipynb").write_text(nb(body + [mk("code", "print(1)")]))
    assert [e[-1] for e in explained_exports(tmp_path / "a.ipynb")] == [True]
    # no later cell uses P: the reason does not hold
    assert [e[-1] for e in explained_exports(tmp_path / "b.ipynb")] == [False]
    assert defined_names("#| export\n@patch\ndef go(self: P): pass") == {"go", "P"}


EMULATORS = ("GloveEmulator", "HandEmulator", "ArmEmulator")  # on the wall clock unless told realtime=False


def wall_clock_calls(code: str) -> list:
    "Calls in a test cell that start an emulated device on the wall clock (an emulator's default, realtime=True)."
    try:
        tree = ast.parse(without_magics(code))
    except SyntaxError:
        return []
    found = []
    for n in ast.walk(tree):
        if not isinstance(n, ast.Call): continue
        name = getattr(n.func, "id", getattr(n.func, "attr", ""))
        rt = {k.arg: k.value for k in n.keywords}.get("realtime")
        told = isinstance(rt, ast.Constant) and rt.value is True
        if told or name == "emulated_teleop" or (name in EMULATORS and rt is None): found.append(name)
    return found


def test_wall_clock_notebooks_run_alone():
    "nbdev-test runs a notebook with a wall-clock emulator after the others, on one process (tests/whole_notebooks.py)."
    from whole_notebooks import IN_BROWSER, RUN_ALL, WALL_CLOCK
    found = {
        p.name
        for p in MODULES
        for c in cells(p)
        if c["cell_type"] == "code" and not src(c).startswith(("#| export", "#| hardware"))
        and wall_clock_calls(src(c))
    }
    missing = found - set(WALL_CLOCK) - set(IN_BROWSER) - set(RUN_ALL)  # pytest runs those whole, its markers decide
    assert missing == set(), f"{sorted(missing)} start a wall-clock emulator: add them to WALL_CLOCK"
    assert all(notebook(n).exists() for n in WALL_CLOCK)


def test_wall_clock_check_sees_an_emulator():
    assert wall_clock_calls("emu = GloveEmulator(seed=3).start()") == ["GloveEmulator"]
    assert wall_clock_calls("lab = Lab(seed=2, realtime=True).start()") == ["Lab"]
    assert wall_clock_calls("e = HandEmulator(World(), realtime=False)\nlab = Lab(seed=2)") == []


README_WORDS_AT_MOST = 1600                # a guide a newcomer reads in ten minutes; dated runs go on the results page

def test_readme_keeps_its_word_budget():
    "README.md (made from nbs/index.ipynb) stays a guide: at most README_WORDS_AT_MOST words, as `wc -w` counts them."
    n = len((ROOT / "README.md").read_text().split())
    assert n <= README_WORDS_AT_MOST, (f"README.md has {n} words (at most {README_WORDS_AT_MOST}): move dated runs and "
                                       "history to nbs/results.ipynb, then `python scripts/docs.py readme`")
