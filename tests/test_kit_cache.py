"""The tiny kit a test run makes once (GIFT_KIT_CACHE, set by scripts/test) and copies to each caller: the copy is
the kit as made, under the caller's own folder, and a second caller waits for it instead of making it again."""
import os
from pathlib import Path

import pytest

from gift.sim import operator


def files(root: Path) -> dict:
    "Every file's bytes and every link's target, by relative path."
    out = {}
    for p in sorted(root.rglob("*")):
        if p.is_symlink(): out[p.relative_to(root)] = ("link", os.readlink(p))
        elif p.is_file(): out[p.relative_to(root)] = p.read_bytes()
    return out


def paths(kit) -> list:
    return [p for v in kit.values() for p in (paths(v) if isinstance(v, dict) else [Path(v)])]


def test_a_cached_kit_is_made_once_and_copied(tmp_path, monkeypatch):
    cache = Path(os.environ.get(operator.KIT_CACHE_ENV) or tmp_path / "cache")  # the run's own: made once already
    monkeypatch.setenv(operator.KIT_CACHE_ENV, str(cache))
    a = operator.tiny_policy_kit(tmp_path / "a", camera_size=(48, 64))
    made = cache / operator._kit_key((48, 64))
    stamp = (made / "kit.json").stat().st_mtime_ns

    def never(*args, **kw): raise AssertionError("the kit was made a second time")
    monkeypatch.setattr(operator, "_make_tiny_kit", never)
    b = operator.tiny_policy_kit(tmp_path / "b", camera_size=(48, 64))
    assert (made / "kit.json").stat().st_mtime_ns == stamp
    # every path the caller gets is under its own folder and there; the files are the kit as made, byte for byte
    for kit, root in ((a, tmp_path / "a"), (b, tmp_path / "b")):
        assert all(p.exists() and p.is_relative_to(root) for p in paths(kit)), kit
        assert files(root) == {k: v for k, v in files(made).items() if k != Path("kit.json")}
    assert a["checkpoints"].keys() == {"with_force", "without_force", "vision_only"} and a["force_target"].exists()
    # another camera size, other code: another kit
    assert operator._kit_key(None) != operator._kit_key((48, 64))
    with pytest.raises(AssertionError, match="made a second time"):
        operator.tiny_policy_kit(tmp_path / "c", camera_size=(24, 32))
