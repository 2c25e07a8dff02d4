"""Where samplab's kernels cache (a per-user folder, never the installed package's), and
`samplers.kernels.drop_stale_caches`: numba keys a kernel's disk cache by its own file,
so a folder's caches are dropped when any source its kernels compile in changes."""

import os
import pathlib
import re

import pytest

import samplers.kernels
from samplers.kernels import cache_root, drop_stale_caches
from samplers.kernels._cache import cache_folder, kernel_cache_path

ROOT = pathlib.Path(__file__).resolve().parents[2]


@pytest.fixture
def cache_dir(tmp_path, monkeypatch):
    """A test's caches in its own folder (`SAMPLAB_CACHE_DIR`). Not for a test that
    imports kernels: numba picks their folder when they are made, for the process."""
    monkeypatch.setenv("SAMPLAB_CACHE_DIR", str(tmp_path / "user-cache"))
    return tmp_path / "user-cache"


def _caches(folder):
    cache = pathlib.Path(cache_folder(folder / "kernel.py"))
    cache.mkdir(parents=True, exist_ok=True)
    for name in ("kernel.f-1.py311.nbi", "kernel.f-1.py311.1.nbc"):
        (cache / name).write_bytes(b"machine code")
    return cache


def test_caches_go_when_a_source_changes_and_stay_while_none_does(tmp_path, cache_dir):
    helper, kernel = tmp_path / "_helper.py", tmp_path / "kernel.py"
    helper.write_text("A = 1\n")
    kernel.write_text("from ._helper import A\n")
    cache = _caches(tmp_path)
    # no stamp yet: nothing says the caches match the sources
    assert drop_stale_caches(str(kernel), ("*.py",), "t") == 2
    assert not list(cache.glob("*.nb?")) and (cache / "t.stamp").exists()
    _caches(tmp_path)
    assert drop_stale_caches(str(kernel), ("*.py",), "t") == 0
    assert len(list(cache.glob("*.nb?"))) == 2
    # the helper alone changes (numba would keep kernel.py's cache)
    helper.write_text("A = 22\n")
    os.utime(helper, ns=(1, 1))
    assert drop_stale_caches(str(kernel), ("*.py",), "t") == 2
    assert drop_stale_caches(str(kernel), ("*.py",), "t") == 0
    # a file the patterns do not name changes nothing
    (tmp_path / "notes.txt").write_text("x")
    _caches(tmp_path)
    assert drop_stale_caches(str(kernel), ("*.py",), "t") == 0


def test_a_symlinked_spelling_of_the_folder_keeps_the_caches(tmp_path, cache_dir):
    """The tour runs raytrace through a symlink while the suite imports it directly:
    the two spellings must not drop the shared caches in turn."""
    real = tmp_path / "pkg"
    real.mkdir()
    (real / "kernel.py").write_text("")
    link = tmp_path / "link"
    link.symlink_to(real)
    cache = _caches(real)
    assert drop_stale_caches(str(real / "kernel.py"), ("*.py",), "t") == 2
    _caches(real)
    assert drop_stale_caches(str(link / "kernel.py"), ("*.py",), "t") == 0
    assert drop_stale_caches(str(real / "kernel.py"), ("*.py",), "t") == 0
    assert len(list(cache.glob("*.nb?"))) == 2


def test_an_unwritable_folder_does_not_stop_the_import(tmp_path):
    kernel = tmp_path / "kernel.py"
    kernel.write_text("")
    cache = tmp_path / "cache"
    cache.write_text("a file where the folder would be")
    assert drop_stale_caches(str(kernel), ("*.py",), "t", cache=str(cache)) == 0


def test_the_cache_folder_is_the_users_and_the_user_can_move_it(tmp_path, cache_dir, monkeypatch):
    assert cache_root() == str(cache_dir)
    folder = pathlib.Path(cache_folder(ROOT / "raytrace" / "render.py"))
    assert folder.is_relative_to(cache_dir) and folder.name.startswith("raytrace_")
    # one folder per source folder: another checkout's raytrace/ has its own
    other = tmp_path / "other" / "raytrace"
    other.mkdir(parents=True)
    assert cache_folder(other / "render.py") != str(folder)
    monkeypatch.delenv("SAMPLAB_CACHE_DIR")
    default = pathlib.Path(cache_root())
    assert default.name == "samplab" and not default.is_relative_to(ROOT)


def test_a_cache_folder_that_cannot_be_written_falls_back_to_the_temporary_one(tmp_path, monkeypatch):
    blocked = tmp_path / "blocked"
    blocked.write_text("a file where the cache folder would be")
    monkeypatch.setenv("SAMPLAB_CACHE_DIR", str(blocked))
    path = pathlib.Path(kernel_cache_path(ROOT / "raytrace" / "render.py"))
    assert not path.is_relative_to(blocked) and not path.is_relative_to(ROOT)
    assert path.name.startswith("raytrace_")


def test_the_kernels_cache_outside_the_package():
    """numba's default caches a kernel in its package's __pycache__: inside site-packages
    for an installed samplab, where pip's uninstall leaves it behind (issue 36)."""
    import raytrace.engine.kernel as kernels

    if not samplers.kernels.available():
        pytest.skip("numba is not installed")
    for dispatcher in (kernels._sample_means, samplers.kernels.pmj02_points):
        path = pathlib.Path(dispatcher._cache._cache_path)
        assert not path.is_relative_to(ROOT), path
        assert path.name.split("_")[0] in ("engine", "kernels"), path


def test_every_raytrace_module_with_kernels_is_in_the_stamp():
    """raytrace.engine.kernel stamps the engine's files and worlds.py: a new module whose
    compiled routines the kernels call must match those patterns (or be stamped too)."""
    source = (ROOT / "raytrace" / "engine" / "kernel.py").read_text()
    patterns = re.search(r'drop_stale_caches\(__file__, \(([^)]*)\)', source).group(1)
    stamped = [p.strip().strip('"') for p in patterns.split(",") if p.strip()]
    engine = ROOT / "raytrace" / "engine"
    compiled = sorted(path for path in [*engine.glob("*.py"), ROOT / "raytrace" / "worlds.py"]
                      if "_jit" in path.read_text())
    assert len(compiled) >= 2, "no compiled module found: the scan is broken"
    for path in compiled:
        relative = pathlib.PurePath(os.path.relpath(path, engine))
        assert any(relative.match(p) for p in stamped), (relative, stamped)