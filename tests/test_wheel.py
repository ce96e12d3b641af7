"The exported package builds as a wheel that installs into a clean environment and finds its bundled example."
import json, os, shutil, subprocess, sys
from pathlib import Path
import pytest
from conftest import ROOT, run_gift

def _find_uv():
    for cand in (os.environ.get("GIFT_UV"), str(ROOT / ".tools" / "bin" / "uv"), shutil.which("uv")):
        if cand and subprocess.run([cand, "--version"], capture_output=True).returncode == 0: return cand

UV = _find_uv()

@pytest.mark.skipif(not UV, reason="uv not found: run the tests through scripts/test, which provides it")
def test_wheel_installs_clean(tmp_path):
    env = {**os.environ, "UV_LINK_MODE": "hardlink", "UV_PYTHON_DOWNLOADS": "never"}
    env.pop("VIRTUAL_ENV", None)
    subprocess.run([UV, "build", "--wheel", "--out-dir", tmp_path / "dist", ROOT], check=True, env=env, capture_output=True)
    wheel, = (tmp_path / "dist").glob("gift-*.whl")
    venv = tmp_path / "venv"
    subprocess.run([UV, "venv", "--quiet", "--python", sys.executable, venv], check=True, env=env)
    py = venv / "bin" / "python"
    # the clean environment gets exactly the locked versions, from uv's cache where it has them
    reqs = tmp_path / "reqs.txt"
    subprocess.run([UV, "export", "--quiet", "--locked", "--no-dev", "--no-hashes", "--no-emit-project", "--project", ROOT, "-o", reqs], check=True, env=env)
    subprocess.run([UV, "pip", "install", "--quiet", "--python", py, "-r", reqs, wheel], check=True, env=env)
    gift = venv / "bin" / "gift"
    assert subprocess.run([gift, "--version"], capture_output=True, text=True, check=True).stdout.strip().startswith("gift ")
    assert "stats" in subprocess.run([gift, "--help"], capture_output=True, text=True, check=True).stdout
    out = tmp_path / "elsewhere"; out.mkdir()
    r = subprocess.run([gift, "stats", "--example", "--out", "ex"], cwd=out, capture_output=True, text=True, env={**env, "MPLBACKEND": "Agg"})
    assert r.returncode == 0, r.stderr
    site = subprocess.run([py, "-c", "import gift; print(gift.__file__)"], cwd=out, capture_output=True, text=True, check=True).stdout
    assert str(ROOT) not in site, "the wheel test imported the checkout, not the installed package"
    assert json.loads((out / "ex" / "report.json").read_text())["headline"] == "force_regulation"
