"""The documentation: README.md generated from nbs/index.ipynb (the nbdev convention, without Quarto, which does not
install here), and the static site built from the notebooks with their committed outputs (mkdocs-material with
mkdocs-jupyter; nothing is executed, so no hardware cell ever runs).

    python scripts/docs.py readme          # write README.md from nbs/index.ipynb
    python scripts/docs.py check-readme    # exit 1 if README.md is not what index.ipynb gives
    python scripts/docs.py site [--out D]  # README, mkdocs.yml's nav, and the site in D (default site/)
    python scripts/docs.py outputs NB...   # run notebooks (Run All, no hardware) and keep their figures and tables
"""

import json, os, re, subprocess, sys
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
NBS, INDEX, README = ROOT / "nbs", ROOT / "nbs" / "index.ipynb", ROOT / "README.md"


def readme_text(index: Path = INDEX) -> str:
    "README.md's text: the landing notebook's markdown cells, in order (it has no code cells)."
    nb = json.loads(index.read_text())
    code = [i for i, c in enumerate(nb["cells"]) if c["cell_type"] != "markdown"]
    if code:
        raise SystemExit(
            f"{index}: cells {code} are not markdown: the landing page is prose only (README.md is made from it)"
        )
    return "\n\n".join("".join(c["source"]).strip("\n") for c in nb["cells"]) + "\n"


def notebook_title(path: Path) -> str:
    "The notebook's first '# ' heading."
    for c in json.loads(path.read_text())["cells"]:
        m = re.search(r"^# (.+)$", "".join(c["source"]), re.M) if c["cell_type"] == "markdown" else None
        if m:
            return m.group(1).strip()
    raise SystemExit(f"{path}: no '# title' heading: every notebook opens with one (nbdev house style)")


# nbs/'s folders, in the site's order after the procedures and pages on top: the modules, layer by layer
SECTIONS = ("foundation", "drivers", "stages", "lerobot", "sim", "faces")


def pages_in(folder: Path) -> list:
    "The notebooks of one folder of nbs/ (not below it), in their order; the landing page apart."
    return sorted(p for p in folder.glob("*.ipynb") if p != INDEX)


def nav() -> list:
    "The site's navigation: the landing page, the procedures and pages, then each layer's notebooks in their order."
    folders = {p.parent for p in NBS.rglob("*.ipynb") if ".ipynb_checkpoints" not in p.parts} - {NBS}
    unknown = sorted(str(f.relative_to(NBS)) for f in folders if f.name not in SECTIONS or f.parent != NBS)
    if unknown: raise SystemExit(f"nbs/{unknown[0]}: a folder the site does not list: add it to SECTIONS (scripts/docs.py)")
    entry = lambda p: {f"{p.stem.split('_')[0]} · {notebook_title(p)}": str(p.relative_to(NBS))}
    return ([{"Home": INDEX.name}] + [entry(p) for p in pages_in(NBS)]
            + [{s: [entry(p) for p in pages_in(NBS / s)]} for s in SECTIONS if (NBS / s).is_dir()])


def mkdocs_config(out: Path) -> dict:
    return {
        "site_name": "gift: Glove-Inferred Force Transfer",
        "docs_dir": str(NBS),
        "site_dir": str(out),
        "use_directory_urls": False,
        "theme": {"name": "material", "font": False},  # no web fonts: the site works offline
        "plugins": [
            {
                "mkdocs-jupyter": {
                    "execute": False,
                    "include_source": True,
                    "ignore_h1_titles": False,
                    "include_requirejs": False,
                    "mathjax_version": 2,
                    "cache_dir": str(ROOT / "build" / "mkdocs-jupyter"),
                }
            }
        ],
        "markdown_extensions": ["tables", "admonition", {"toc": {"permalink": True}}],
        "extra_css": ["stylesheets/gift.css"],  # long code lines wrap, never cut at the column's edge
        "exclude_docs": ".ipynb_checkpoints/\n*.py\n",
        "nav": nav(),
    }


def build_site(out: Path) -> Path:
    "Write README.md, then build the site into `out` (mkdocs' strict mode: a broken nav entry fails the build)."
    README.write_text(readme_text())
    cfg = ROOT / "build" / "mkdocs.yml"
    cfg.parent.mkdir(exist_ok=True)
    cfg.write_text(json.dumps(mkdocs_config(out), indent=1))  # JSON is YAML
    env = dict(os.environ, NO_MKDOCS_2_WARNING="1")
    subprocess.run([sys.executable, "-m", "mkdocs", "build", "--quiet", "-f", str(cfg)], check=True, cwd=ROOT, env=env)
    for page in out.rglob("*.html"):
        page.write_text(offline(page.read_text()))
    return out / "index.html"


def offline(html: str) -> str:
    "The page without the MathJax it would fetch from a CDN (the notebooks have no math): the site loads nothing remote."
    return re.sub(r'<script src="https://[^"]*mathjax[^"]*">\s*</script>', "", html, flags=re.I)


KEPT = ("image/png", "text/html")  # what a reader should see: figures, tables
STAGES = (
    "00_glove_calibration",
    "01_capture",
    "02_retarget_fit",
    "03_free_space_baseline",
    "04_train_act",
    "05_rollouts",
    "06_stats",
    "06a_figures",
)


def kept_outputs(outputs: list) -> list:
    "The outputs worth committing: figures and tables (a rich display or a result), without metadata or counts."
    out = []
    for o in outputs:
        if o.get("output_type") not in ("display_data", "execute_result"):
            continue
        data = {k: v for k, v in o.get("data", {}).items() if k in KEPT}
        if not data:
            continue
        if "text/plain" in o.get("data", {}):
            data["text/plain"] = o["data"]["text/plain"]
        out.append({"output_type": "display_data", "metadata": {}, "data": data})
    return out


def commit_outputs(name: str) -> int:
    """Run notebook `name` as Run All does (a real kernel, rehearsal cells too, hardware cells skipped) in a scratch
    folder; write its figures and tables back into nbs/ (every other output cleared). Returns how many cells kept one."""
    import shutil, tempfile
    import nbclient, nbformat

    name = name if name.endswith(".ipynb") else f"{name}.ipynb"
    src = next(p for p in NBS.rglob(name) if ".ipynb_checkpoints" not in p.parts)
    with tempfile.TemporaryDirectory() as tmp:
        shutil.copy(src, Path(tmp) / src.name)
        nb = nbformat.read(Path(tmp) / src.name, as_version=4)
        for k in ("GIFT_HARDWARE", "MPLBACKEND"):
            os.environ.pop(k, None)  # the kernel inherits this environment
        os.environ["HF_HUB_OFFLINE"] = "1"
        nbclient.NotebookClient(nb, timeout=600, kernel_name="python3", resources={"metadata": {"path": tmp}}).execute()
    ran = {c.get("id"): c.get("outputs", []) for c in nb.cells if c.cell_type == "code"}
    raw = json.loads(src.read_text())
    kept = 0
    for c in raw["cells"]:
        if c["cell_type"] != "code":
            continue
        c["outputs"] = kept_outputs(ran.get(c.get("id"), []))
        c["execution_count"] = None
        kept += bool(c["outputs"])
    src.write_text(json.dumps(raw, indent=1, ensure_ascii=False) + "\n")
    return kept


def main(argv=None):
    argv = sys.argv[1:] if argv is None else argv
    cmd = argv[0] if argv else "site"
    if cmd == "readme":
        README.write_text(readme_text())
    elif cmd == "check-readme":
        if README.read_text() != readme_text():
            print(
                "FAIL: README.md is not what nbs/index.ipynb gives. Fix: edit nbs/index.ipynb (not README.md), then run "
                "python scripts/docs.py readme",
                file=sys.stderr,
            )
            return 1
    elif cmd == "outputs":
        for name in argv[1:] or STAGES:
            print(f"{name}: {commit_outputs(name)} cells keep a figure or a table")
    elif cmd == "site":
        out = Path(argv[argv.index("--out") + 1]) if "--out" in argv else ROOT / "site"
        print(f"docs: {build_site(out.resolve())}")
    else:
        print(__doc__, file=sys.stderr)
        return 2
    return 0


if __name__ == "__main__":
    sys.exit(main())
