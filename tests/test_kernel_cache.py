"""numba keys a kernel's disk cache by its own file; `samplers.kernels.drop_stale_caches`
drops a folder's caches when any source its kernels compile in changes."""

import os
import pathlib
import re

from samplers.kernels import drop_stale_caches

ROOT = pathlib.Path(__file__).resolve().parents[1]


def _caches(folder):
    cache = folder / "__pycache__"
    cache.mkdir(exist_ok=True)
    for name in ("kernel.f-1.py311.nbi", "kernel.f-1.py311.1.nbc"):
        (cache / name).write_bytes(b"machine code")
    return cache


def test_caches_go_when_a_source_changes_and_stay_while_none_does(tmp_path):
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


def test_a_symlinked_spelling_of_the_folder_keeps_the_caches(tmp_path):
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
    (tmp_path / "__pycache__").write_text("a file where the folder would be")
    assert drop_stale_caches(str(kernel), ("*.py",), "t") == 0


def test_every_raytrace_module_with_kernels_is_in_the_stamp():
    """raytrace._kernels stamps _fill*.py, _kernels.py and worlds.py: a new module whose
    compiled routines the kernels call must match those patterns (or be stamped too)."""
    source = (ROOT / "raytrace" / "_kernels.py").read_text()
    patterns = re.search(r'drop_stale_caches\(__file__, \(([^)]*)\)', source).group(1)
    stamped = [p.strip().strip('"') for p in patterns.split(",") if p.strip()]
    compiled = sorted(path.name for path in (ROOT / "raytrace").glob("*.py")
                      if "@_jit" in path.read_text())
    assert compiled, "no compiled module found: the scan is broken"
    for name in compiled:
        assert any(pathlib.PurePath(name).match(p) for p in stamped), (name, stamped)
