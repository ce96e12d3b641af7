"""The nbdev house style, checked on every notebook: the opening (`#| default_exp`, a title, a one-line summary), no `;`
joining statements, and two ratchets that may only go down as the backlog of #18 is worked off: code lines over 120
characters, and exported cells followed by another exported cell instead of their test or example."""

import io, json, tokenize
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
NOTEBOOKS = sorted((ROOT / "nbs").glob("*.ipynb"))
MODULES = [p for p in NOTEBOOKS if p.name != "index.ipynb"]
LONG_LINES_AT_MOST = 188  # 616 when #18 was filed
UNTESTED_EXPORTS_AT_MOST = 60  # of 319 exported cells (152 at the start of this wave)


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


def semicolon_joins(code: str) -> int:
    "Statements joined by `;` (the token, not a `;` inside a string or comment)."
    lines = "\n".join("#" + l if l.lstrip().startswith(("%", "!")) else l for l in code.split("\n"))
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


def untested_exports(cs: list) -> int:
    "Exported cells whose next code cell is another exported cell (or none): no test or example right after them."
    code = [src(c) for c in cs if c["cell_type"] == "code"]
    return sum(
        s.startswith("#| export") and (k + 1 == len(code) or code[k + 1].startswith("#| export"))
        for k, s in enumerate(code)
    )


def test_exported_cells_untested_do_not_grow():
    n = sum(untested_exports(cells(p)) for p in MODULES)
    assert n <= UNTESTED_EXPORTS_AT_MOST, (
        f"{n} exported cells are followed by another exported cell (at most {UNTESTED_EXPORTS_AT_MOST}): "
        "put each new definition's test or example right after it"
    )


def test_untested_exports_counts_what_it_should():
    mk = lambda kind, s: {"cell_type": kind, "source": [s]}
    cs = [
        mk("code", "#| export\ndef f(): pass"),
        mk("markdown", "why"),
        mk("code", "#| export\ndef g(): pass"),
        mk("code", "test_eq(g(), None)"),
    ]
    assert untested_exports(cs) == 1
