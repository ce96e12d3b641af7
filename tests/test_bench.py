"`gift bench --quick` runs every benchmark of the suite to the end (crashes only: no number is judged here)."
import json
from conftest import run_gift

def test_bench_quick_suite_runs(tmp_path):
    r = run_gift("bench", "--quick", "--json", tmp_path / "bench.json", check=False)
    res = json.loads((tmp_path / "bench.json").read_text())
    errors = [(x["name"], x["error"]) for x in res["rows"] if x.get("error")]
    assert r.returncode == 0 and not errors, (errors, r.stdout[-2000:], r.stderr[-2000:])
    assert len(res["rows"]) == 9 and "| figure |" in r.stdout
