# Sourced by scripts/demo and scripts/test: make sure .venv exists and matches uv.lock.
# Idempotent: a second run with nothing changed takes a second or two.
set -euo pipefail
ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
cd "$ROOT"
export UV_PYTHON_DOWNLOADS=never          # use the machine's Python 3.12 (pyenv, apt or uv-managed), never fetch one

export HF_HUB_OFFLINE="${HF_HUB_OFFLINE:-1}"
export PIP_DISABLE_PIP_VERSION_CHECK=1
export UV_COMPILE_BYTECODE=1              # this machine sets PYTHONDONTWRITEBYTECODE: compile once at install, or every import of pandas/scipy pays ~3 s

find_python() {
    for cand in python3.12 "$(pyenv prefix 3.12 2>/dev/null)/bin/python3.12" /usr/bin/python3.12 python3; do
        [ -n "$cand" ] || continue
        # print the real interpreter, not a pyenv shim (uv would otherwise see a new Python and rebuild .venv), and
        # not another project's virtual environment that happens to be active (it has no pip to install uv with)
        if command -v "$cand" >/dev/null 2>&1 && "$cand" -c 'import sys; sys.exit(sys.version_info[:2] != (3, 12))' 2>/dev/null; then
            "$cand" -c 'import sys; print(getattr(sys, "_base_executable", None) or sys.executable)'; return 0
        fi
    done
    echo "gift: no Python 3.12 found. Install it (pyenv install 3.12, apt install python3.12 or uv python install 3.12) and rerun." >&2
    return 1
}

find_uv() {
    if command -v uv >/dev/null 2>&1 && uv --version >/dev/null 2>&1; then command -v uv; return 0; fi
    if [ -x "$ROOT/.tools/bin/uv" ]; then echo "$ROOT/.tools/bin/uv"; return 0; fi
    local py; py="$(find_python)"
    echo "gift: installing uv into .tools/ (once)" >&2
    "$py" -m pip install --quiet --root-user-action=ignore --target "$ROOT/.tools" "uv>=0.9,<1" >&2
    echo "$ROOT/.tools/bin/uv"
}

UV="$(find_uv)"
PY="$(find_python)"
export UV_PYTHON="$PY"
if ! "$UV" sync --locked --extra dev --quiet 2>/tmp/gift-uv-sync.$$; then
    cat /tmp/gift-uv-sync.$$ >&2; rm -f /tmp/gift-uv-sync.$$
    echo "gift: 'uv sync' failed (above). If uv.lock is out of date, run: $UV lock" >&2
    exit 1
fi
rm -f /tmp/gift-uv-sync.$$
export PATH="$ROOT/.venv/bin:$PATH"
export VIRTUAL_ENV="$ROOT/.venv"
export GIFT_UV="$UV"

# The tests' temporary folders (datasets, checkpoints, emulator links, pytest's tmp_path: a few GB a run) under one
# folder, removed when the calling script exits, so a kept machine does not fill its disk run after run.
scratch_tmpdir() {
    export TMPDIR="$(mktemp -d "${TMPDIR:-/tmp}/$1.XXXXXX")"
    trap 'rm -rf "$TMPDIR"' EXIT
}
