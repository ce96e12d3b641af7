"""The notebooks pytest runs whole in a real kernel, every cell in order (the rehearsal cells included): in JupyterLab
in Chromium (tests/test_browser.py) and by Run All through nbclient (tests/test_run_all.py). scripts/test leaves
them out of nbdev-test, which would run every one of their cells a second time: each of their assertions still runs
in CI, once, and a cell that fails fails the test that ran it. Chromium is installed here first where it is missing
(as root, with apt-get); where none can run, the browser's notebooks stay in nbdev-test.
The notebooks that run an emulated device on the wall clock (WALL_CLOCK) are tested by nbdev-test on one process
after the others, with nothing beside them, like pytest's realtime tests: beside a training the machine stalls a
thread for up to 0.3 s, longer than the drivers' reply timeouts and the cells' timing checks allow.
Run: python tests/whole_notebooks.py  (prints nbdev-test's --skip-file-re; --browser: the notebooks left to the
browser tests, for GIFT_LEFT_TO_BROWSER, which makes those tests fail rather than skip without Chromium;
--wall-clock: the --file-re of the WALL_CLOCK notebooks)"""

import importlib.util, re, sys
from pathlib import Path

sys.path.insert(0, str(Path(__file__).parent))

NBS = Path(__file__).resolve().parents[1] / "nbs"


def all_notebooks() -> list:
    "Every notebook under nbs/: the procedures and pages on top, the modules in a folder per layer."
    return sorted(p for p in NBS.rglob("*.ipynb") if ".ipynb_checkpoints" not in p.parts)


def notebook(name: str) -> Path:
    "The notebook called `name`, in whichever folder of nbs/ it lives."
    found = [p for p in all_notebooks() if p.name == name]
    assert len(found) == 1, f"{name}: {len(found)} notebooks of that name under nbs/"
    return found[0]

IN_BROWSER = ("00_glove_calibration.ipynb", "01_capture.ipynb", "02_retarget_fit.ipynb", "05_rollouts.ipynb")
PROCEDURES = ("03_free_space_baseline.ipynb", "04e_train_panel.ipynb")  # procedures the browser test does not open
RUN_ALL = PROCEDURES + ("04_train_act.ipynb",)  # the training procedure too (its panel is 04e's)
NBDEV_SKIP = r"^[_.]"  # nbdev-test's own default: hidden and private files
# an emulated device on the wall clock behind a driver's timeouts, or a wall-clock pacing check
# (tests/test_house_style.py finds every notebook that starts such an emulator and checks it is here)
WALL_CLOCK = ("12_glove_driver.ipynb", "15_hand_driver.ipynb", "17a_sim_camera.ipynb", "18_lab.ipynb",
              "19a_lerobot_robot.ipynb", "19c_lerobot_glove.ipynb", "19d_teleop.ipynb")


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
    return "|".join([NBDEV_SKIP, names_re(names)]) if names else NBDEV_SKIP


def names_re(names) -> str:
    "A regex matching exactly these file names."
    return "|".join(f"^{re.escape(n)}$" for n in names)


if __name__ == "__main__":
    if sys.argv[1:] == ["--browser"]: sys.stdout.write(" ".join(n for n in run_whole() if n in IN_BROWSER) + "\n")
    elif sys.argv[1:] == ["--wall-clock"]: sys.stdout.write(names_re(WALL_CLOCK) + "\n")
    else: sys.stdout.write(skip_file_re() + "\n")
