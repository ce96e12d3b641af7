"""The notebooks pytest runs whole in a real kernel, every cell in order (the rehearsal cells included): in JupyterLab
in Chromium (tests/test_browser.py) and by Run All through nbclient (tests/test_run_all.py). scripts/test leaves
them out of nbdev-test, which would run every one of their cells a second time: each of their assertions still runs
in CI, once, and a cell that fails fails the test that ran it. Chromium is installed here first where it is missing
(as root, with apt-get); where none can run, the browser's notebooks stay in nbdev-test.
Run: python tests/whole_notebooks.py  (prints nbdev-test's --skip-file-re; --browser: the notebooks left to the
browser tests, for GIFT_LEFT_TO_BROWSER, which makes those tests fail rather than skip without Chromium)"""

import importlib.util, re, sys
from pathlib import Path

sys.path.insert(0, str(Path(__file__).parent))

IN_BROWSER = ("00_glove_calibration.ipynb", "01_capture.ipynb", "02_retarget_fit.ipynb", "05_rollouts.ipynb")
PROCEDURES = ("03_free_space_baseline.ipynb", "04e_train_panel.ipynb")  # procedures the browser test does not open
RUN_ALL = PROCEDURES + ("04_train_act.ipynb",)  # the training procedure too (its panel is 04e's)
NBDEV_SKIP = r"^[_.]"  # nbdev-test's own default: hidden and private files


def browser_can_run() -> bool:
    "Playwright is installed and Chromium is here, installed now where it can be (as root, with apt-get)."
    if importlib.util.find_spec("playwright") is None: return False
    from browser import find_chromium
    return find_chromium()[0] is not None


def run_whole() -> tuple:
    "The notebooks this run of pytest runs whole."
    nbclient = importlib.util.find_spec("nbclient") is not None
    return (IN_BROWSER if browser_can_run() else ()) + (RUN_ALL if nbclient else ())


def skip_file_re(names=None) -> str:
    "nbdev-test's --skip-file-re: its default, and the notebooks pytest runs whole."
    names = run_whole() if names is None else names
    return "|".join([NBDEV_SKIP, *(f"^{re.escape(n)}$" for n in names)])


if __name__ == "__main__":
    if sys.argv[1:] == ["--browser"]: sys.stdout.write(" ".join(n for n in run_whole() if n in IN_BROWSER) + "\n")
    else: sys.stdout.write(skip_file_re() + "\n")
