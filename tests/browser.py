"""Helpers for the tests that use a real browser: the machine's Chromium (installed with apt-get when missing, since
Playwright cannot download its own browser here), a JupyterLab server on a free local port, and Run All."""

import json, os, re, shutil, socket, subprocess, sys, time, urllib.request
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]
ARTEFACTS = Path(os.environ.get("GIFT_TEST_ARTEFACTS", ROOT / "test-artefacts"))


def _on_path() -> str | None:
    return next(filter(None, map(shutil.which, ("chromium", "chromium-browser", "google-chrome"))), None)


def find_chromium() -> tuple[str | None, str]:
    ("The machine's Chromium, installed from Debian's packages (as root) when missing; or None and why. One install "
     "at a time (a lock file): pytest's workers would otherwise race for apt-get's lock.")
    import fcntl, tempfile
    if found := _on_path(): return found, ""
    if os.geteuid() != 0 or not shutil.which("apt-get"):
        return None, "no Chromium here and no way to install it (needs root and apt-get): apt-get install chromium"
    with open(Path(tempfile.gettempdir()) / "gift-chromium-install.lock", "w") as lock:
        fcntl.flock(lock, fcntl.LOCK_EX)
        env = dict(os.environ, DEBIAN_FRONTEND="noninteractive")
        for cmd in (["apt-get", "update", "-qq"], ["apt-get", "install", "-y", "-qq", "chromium"]):
            if _on_path(): break                             # another worker installed it while this one waited
            r = subprocess.run(cmd, env=env, capture_output=True, text=True, timeout=900)
            if r.returncode != 0:
                return None, f"Chromium could not be installed ({' '.join(cmd)}: {r.stderr.strip()[-300:]})"
    found = _on_path()
    return (found, "") if found else (None, "apt-get installed chromium but it is not on PATH")


def chromium_path() -> str:
    ("The machine's Chromium (`find_chromium`); where there is none the test is skipped, unless scripts/test left "
     "notebooks to the browser tests (GIFT_LEFT_TO_BROWSER): then it fails, since nothing else would run them.")
    found, why = find_chromium()
    if found: return found
    if os.environ.get("GIFT_LEFT_TO_BROWSER"):
        pytest.fail(f"{why}; nbdev-test left {os.environ['GIFT_LEFT_TO_BROWSER']} to the browser tests")
    pytest.skip(why)


def free_port() -> int:
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


class JupyterLab:
    "A JupyterLab server on 127.0.0.1 serving `root`, with a token; `url(path)` opens a notebook."

    def __init__(self, root: Path, log: Path):
        self.root, self.port, self.token = Path(root), free_port(), os.urandom(12).hex()
        env = dict(os.environ, HF_HUB_OFFLINE="1", JUPYTER_PLATFORM_DIRS="1")
        env.pop("MPLBACKEND", None)  # the kernel's own inline backend
        self.log = open(log, "w")
        self.proc = subprocess.Popen(
            [
                sys.executable,
                "-m",
                "jupyterlab",
                "--no-browser",
                f"--port={self.port}",
                "--ip=127.0.0.1",
                f"--IdentityProvider.token={self.token}",
                f"--ServerApp.root_dir={self.root}",
                "--ServerApp.open_browser=False",
                "--LabApp.news_url=",
                "--ServerApp.allow_root=True",
            ],
            cwd=self.root,
            env=env,
            stdout=self.log,
            stderr=subprocess.STDOUT,
        )
        self._wait()

    def _wait(self, timeout: float = 90.0):
        end = time.monotonic() + timeout
        while time.monotonic() < end:
            if self.proc.poll() is not None:
                raise RuntimeError(f"JupyterLab exited ({self.proc.returncode}): see {self.log.name}")
            try:
                urllib.request.urlopen(f"http://127.0.0.1:{self.port}/api/status?token={self.token}", timeout=2)
                return
            except OSError:
                time.sleep(0.5)
        raise TimeoutError(f"JupyterLab did not answer within {timeout} s: see {self.log.name}")

    def url(self, path: str) -> str:
        "The notebook in a workspace of its own, reset (only this notebook open)."
        ws = Path(path).stem.replace("_", "-")
        return f"http://127.0.0.1:{self.port}/lab/workspaces/{ws}/tree/{path}?reset&token={self.token}"

    def shutdown_kernels(self):
        "Shut down every kernel this server runs: a notebook's panels keep their live threads (and a core) otherwise."
        import json
        base = f"http://127.0.0.1:{self.port}/api/kernels"
        with urllib.request.urlopen(f"{base}?token={self.token}", timeout=10) as r:
            kernels = json.loads(r.read())
        for k in kernels:
            req = urllib.request.Request(f"{base}/{k['id']}?token={self.token}", method="DELETE")
            urllib.request.urlopen(req, timeout=30).close()
        return len(kernels)

    def close(self):
        self.proc.terminate()
        try:
            self.proc.wait(20)
        except subprocess.TimeoutExpired:
            self.proc.kill()
        self.log.close()


def open_notebook(page, lab: JupyterLab, name: str):
    "Open a notebook and wait until its kernel is idle."
    page.goto(lab.url(name))
    page.wait_for_selector(".jp-Notebook .jp-Cell", timeout=120_000)
    dialog = page.locator(".jp-Dialog:has-text('Select Kernel')")
    try:
        dialog.wait_for(timeout=10_000)
    except Exception:
        pass  # the kernel started without asking
    else:
        dialog.locator("button.jp-mod-accept").click()
    page.wait_for_selector(".jp-Notebook-ExecutionIndicator[data-status='idle']", timeout=120_000)
    news = page.locator(".jp-Notification-Toast-default:has-text('Jupyter news') button:text-is('No')")
    if news.count():
        news.first.click()  # JupyterLab's news question, answered
    wait_idle(page, 120)


def wait_idle(page, timeout_s: float):
    "Wait until the kernel is idle and no cell is queued or running."
    page.wait_for_function(
        """() => {
            const busy = [...document.querySelectorAll('.jp-InputPrompt')].some(p => p.textContent.includes('*'));
            const st = document.querySelector('.jp-Notebook-ExecutionIndicator, .jp-Toolbar-kernelStatus');
            const idle = !st || !(st.getAttribute('data-status') === 'busy');
            return !busy && idle;
        }""",
        timeout=timeout_s * 1000,
        polling=500,
    )


def run_all(page, timeout_s: float):
    "Run All from the Run menu, as a person does, and wait until every cell has run."
    page.click("li.lm-MenuBar-item:has-text('Run')")
    page.click("li.lm-Menu-item[data-command='runmenu:run-all']")
    page.wait_for_function(
        "() => [...document.querySelectorAll('.jp-InputPrompt')].some(p => p.textContent.includes('*'))",
        timeout=30_000,
        polling=200,
    )
    wait_idle(page, timeout_s)


def save_and_read(page, lab: JupyterLab, name: str) -> dict:
    "Save the notebook from the browser and read what was saved (the outputs as the browser received them)."
    before = (lab.root / name).stat().st_mtime
    page.keyboard.press("Control+s")
    end = time.monotonic() + 30
    while (lab.root / name).stat().st_mtime == before and time.monotonic() < end:
        time.sleep(0.2)
    return json.loads((lab.root / name).read_text())


def failing_line(traceback: list[str]) -> str:
    "' at: <line>', the innermost source line an IPython traceback points at ('---->'), or '' where it has none."
    lines = [re.sub(r"\x1b\[[0-9;]*m", "", l) for t in traceback for l in t.splitlines()]
    marked = [l.split("---->", 1)[1].strip() for l in lines if "---->" in l]
    return f" at: {marked[-1]}" if marked else ""


def errors_in(nb: dict) -> list[str]:
    "Every error output, and every stderr stream that holds a traceback, as 'cell N: ...' lines."
    out = []
    for i, c in enumerate(nb["cells"]):
        for o in c.get("outputs", []):
            if o["output_type"] == "error":
                out.append(f"cell {i}: {o['ename']}: {o['evalue']}{failing_line(o.get('traceback', []))}")
            elif o["output_type"] == "stream" and o["name"] == "stderr" and "Traceback" in "".join(o["text"]):
                out.append(f"cell {i}: {''.join(o['text'])[-300:]}")
    # nbdev-test leaves these notebooks to this test (tests/whole_notebooks.py): every code cell must have run
    out += [f"cell {i}: never ran" for i, c in enumerate(nb["cells"])
            if c["cell_type"] == "code" and c["source"] and not c.get("execution_count")]
    return out
