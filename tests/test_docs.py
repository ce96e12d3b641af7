"""The documentation site: built by the README's command (scripts/docs, here its Python half into a temporary folder),
every notebook has a page with its committed outputs and nothing executed, and Chromium opens the pages without an
error or a request that leaves the machine. README.md is what nbs/index.ipynb gives."""

import html, importlib.util, json, re

import pytest

from browser import ARTEFACTS, ROOT, chromium_path
from whole_notebooks import all_notebooks, notebook

pw = pytest.importorskip("playwright.sync_api")
spec = importlib.util.spec_from_file_location("docs", ROOT / "scripts" / "docs.py")
docs = importlib.util.module_from_spec(spec)
spec.loader.exec_module(docs)


@pytest.fixture(scope="module")
def site(tmp_path_factory):
    out = tmp_path_factory.mktemp("site")
    index = docs.build_site(out)
    assert index.exists()
    return out


def test_readme_is_the_landing_notebook():
    assert (ROOT / "README.md").read_text() == docs.readme_text()
    assert "scripts/docs" in docs.readme_text()  # the README names the docs command


def test_every_notebook_has_a_page(site):
    for nb in all_notebooks():
        page = site / nb.relative_to(ROOT / "nbs").with_suffix(".html")
        assert page.exists(), f"no page for {nb.name}"
        text = html.unescape(re.sub(r"<[^>]+>", "", page.read_text()))
        assert docs.notebook_title(nb).replace("`", "") in text, nb.name
    assert docs.mkdocs_config(site)["plugins"][0]["mkdocs-jupyter"]["execute"] is False  # no cell ever runs


def test_no_hardware_cell_ran(site):
    "The site shows the notebooks' committed outputs only: a hardware cell has none (it never ran)."
    for nb in all_notebooks():
        for c in json.loads(nb.read_text())["cells"]:
            if c["cell_type"] == "code" and "#| hardware" in "".join(c["source"]):
                assert c["outputs"] == [], nb.name


def test_pages_open_in_chromium(site):
    (ARTEFACTS / "docs").mkdir(parents=True, exist_ok=True)
    with pw.sync_playwright() as p:
        b = p.chromium.launch(executable_path=chromium_path(), args=["--no-sandbox", "--disable-dev-shm-usage"])
        page = b.new_page(viewport={"width": 1300, "height": 900})
        problems = []
        page.on("pageerror", lambda e: problems.append(f"page error: {e}"))
        page.on("console", lambda m: m.type == "error" and problems.append(f"console: {m.text}"))
        page.on("requestfailed", lambda r: problems.append(f"request failed: {r.url}"))
        for name in ("index", "00_glove_calibration", "05_rollouts", "06_stats"):
            page.goto((site / f"{name}.html").as_uri())
            page.wait_for_load_state("networkidle")
            assert page.locator("nav.md-nav").count() > 0, name  # the site's navigation is there
            page.screenshot(path=str(ARTEFACTS / "docs" / f"{name}.png"))
        assert page.locator("a.md-nav__link:has-text('Glove calibration')").count() > 0
        b.close()
    assert problems == []


def test_stage_notebooks_show_their_figures():
    "Each stage notebook keeps the figures or tables of its small run as committed outputs, and nothing else."
    for name in docs.STAGES:
        cells = [
            c for c in json.loads(notebook(f"{name}.ipynb").read_text())["cells"] if c["cell_type"] == "code"
        ]
        kept = [o for c in cells for o in c["outputs"]]
        assert any(set(docs.KEPT) & set(o.get("data", {})) for o in kept), f"{name}: no committed figure or table"
        assert all(o["output_type"] == "display_data" and set(o["data"]) <= {*docs.KEPT, "text/plain"} for o in kept), (
            name
        )


def test_long_code_lines_wrap_in_the_page(site):
    "A code line wider than the column wraps (gift.css), never cut at the column's edge: no code block hides text."
    with pw.sync_playwright() as p:
        b = p.chromium.launch(executable_path=chromium_path(), args=["--no-sandbox", "--disable-dev-shm-usage"])
        page = b.new_page(viewport={"width": 1300, "height": 900})
        page.goto((site / "04_train_act.html").as_uri())
        page.wait_for_load_state("networkidle")
        cut = page.evaluate("() => [...document.querySelectorAll('pre')].filter(e => e.scrollWidth > e.clientWidth + 2)"
                            ".length")
        b.close()
    assert cut == 0, f"{cut} code blocks are wider than their column"
