"""What a user of a built package gets, not the checkout (issue 24).

``pip wheel .`` once gave 65 files and no ``raytrace/exact``, ``analysis/cli``, ...: an
editable install hid it for months. Here the sdist is built from the tracked files, the
wheel from the sdist (as ``python -m build`` and a package index do), the wheel is
installed into a fresh virtual environment (not editable) and the commands run from a
folder outside the checkout.
"""

from __future__ import annotations

import os
import shutil
import subprocess
import sys
import sysconfig
import tarfile
import zipfile
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[2]
PACKAGES = ("samplers", "raytrace", "analysis")

# one worker for the module: its fixtures build the sdist and the wheel and install it
# (once per worker that runs one of its tests, and each worker then compiled the kernels
# for its own copy)
pytestmark = pytest.mark.xdist_group("wheel")


def _tracked_files():
    """The files a clean checkout has (git's list; the tree less caches where git is absent)."""
    try:
        out = subprocess.run(["git", "ls-files", "-z"], cwd=ROOT, capture_output=True, check=True)
        names = [n for n in out.stdout.decode().split("\0") if n]
    except (OSError, subprocess.CalledProcessError):
        names = [str(p.relative_to(ROOT)) for p in ROOT.rglob("*") if p.is_file()
                 and not {".venv", ".git", "build", "__pycache__"} & set(p.relative_to(ROOT).parts)]
    return [n for n in names if (ROOT / n).is_file()]


def _package_files():
    """Every tracked file of the three packages: the .py modules and the data they read."""
    return sorted(n for n in _tracked_files() if n.split("/")[0] in PACKAGES)


@pytest.fixture(scope="module")
def dist(tmp_path_factory):
    """(sdist, wheel) built from a copy of the tracked files, the wheel from the sdist."""
    source = tmp_path_factory.mktemp("source")
    for name in _tracked_files():
        (source / name).parent.mkdir(parents=True, exist_ok=True)
        shutil.copy2(ROOT / name, source / name)
    out = tmp_path_factory.mktemp("dist")
    build = subprocess.run([sys.executable, "-m", "build", "--outdir", str(out), str(source)],
                           capture_output=True, text=True)
    assert build.returncode == 0, build.stdout[-3000:] + build.stderr[-3000:]
    lines = (build.stdout + build.stderr).splitlines()
    # setuptools' own warnings (a package left out of the configuration, say); pip's and
    # the build folder's messages about this machine are not the project's
    warnings = [line for line in lines if "Warning" in line and "byte-compil" not in line]
    assert not warnings, "\n".join(warnings)
    (sdist,) = out.glob("*.tar.gz")
    (wheel,) = out.glob("*.whl")
    return sdist, wheel


@pytest.mark.slow
def test_the_wheel_and_the_sdist_hold_every_file_of_the_packages(dist):
    sdist, wheel = dist
    expected = _package_files()
    assert any(n.endswith(".npy") for n in expected) and any(n.endswith(".toml") for n in expected)
    assert len(expected) > 100        # the three packages, not a stray subset of them
    in_wheel = set(zipfile.ZipFile(wheel).namelist())
    assert [n for n in expected if n not in in_wheel] == []
    with tarfile.open(sdist) as archive:
        in_sdist = {name.split("/", 1)[1] for name in archive.getnames() if "/" in name}
    assert [n for n in expected if n not in in_sdist] == []
    strays = [n for n in in_wheel if n.split("/")[0] in PACKAGES and n not in expected]
    assert strays == []               # no caches, no build products


@pytest.fixture(scope="module")
def installed(dist, tmp_path_factory):
    """A fresh virtual environment with the wheel installed (not editable).

    The dependencies come from this environment's site-packages through a ``.pth``
    line (a path line adds the folder but runs none of its ``.pth`` files, so this
    environment's editable samplab stays out); samplab itself only from the wheel.
    """
    _, wheel = dist
    venv = tmp_path_factory.mktemp("fresh") / "venv"
    subprocess.run([sys.executable, "-m", "venv", str(venv)], check=True, capture_output=True)
    python = venv / "bin" / "python"
    install = subprocess.run([str(python), "-m", "pip", "install", "--no-deps", "--no-index",
                              "--quiet", str(wheel)], capture_output=True, text=True)
    assert install.returncode == 0, install.stderr
    purelib = subprocess.run([str(python), "-c", "import sysconfig; print(sysconfig.get_paths()['purelib'])"],
                             capture_output=True, text=True, check=True).stdout.strip()
    ours = {sysconfig.get_paths()["purelib"], sysconfig.get_paths()["platlib"]}
    Path(purelib, "samplab-test-dependencies.pth").write_text("\n".join(sorted(ours)) + "\n")
    return venv, Path(purelib)


def _run(venv, folder, *args):
    env = {k: v for k, v in os.environ.items() if k not in ("PYTHONPATH", "PYTHONHOME")}
    # the kernels the fresh environment compiles die with it, not in the user's cache
    # (a folder per run there, for a site-packages no later run has)
    env.update(MPLBACKEND="Agg", SAMPLAB_CACHE_DIR=str(venv.parent / "kernel-cache"))
    return subprocess.run([str(venv / "bin" / args[0]), *args[1:]], cwd=folder, capture_output=True,
                          text=True, env=env, timeout=300)


@pytest.mark.slow
def test_the_installed_packages_come_from_the_wheel(installed, tmp_path):
    venv, purelib = installed
    out = _run(venv, tmp_path, "python", "-c", "import samplers, raytrace, analysis, raytrace.exact, "
               "analysis.cli, analysis.audit, analysis.figures, analysis.studies; "
               "print(samplers.__file__, raytrace.__file__, analysis.__file__)")
    assert out.returncode == 0, out.stderr
    for path in out.stdout.split():
        assert Path(path).resolve().is_relative_to(purelib.resolve()), path
        assert not Path(path).resolve().is_relative_to(ROOT)


@pytest.mark.slow
@pytest.mark.parametrize("args, expect", [
    (["scenes"], "checker-pinhole"),
    (["reference", "--scene", "checker-pinhole", "-o", "ref.npy"], '"method": "bounded-checkerboard"'),
    (["audit", "pmj02", "--n", "16"], "t-value"),
    (["figures", "-o", "figs", "--only", "gallery", "--quick"], ""),
    (["samplers"], "sobol-owen"),
    (["scenes", "--show", "checker-front"], 'name = "checker-front"'),     # issue 36
    (["sweep", "--example"], 'samplers = ["uniform", "jittered", "nrooks"]'),
])
def test_the_console_script_runs_from_another_folder(installed, tmp_path, args, expect):
    venv, _ = installed
    out = _run(venv, tmp_path, "samplab", *args)
    assert out.returncode == 0, out.stderr[-2000:]
    assert expect in out.stdout + out.stderr
    if args[0] == "reference":
        assert (tmp_path / "ref.npy").stat().st_size > 0
    if args[0] == "figures":
        assert (tmp_path / "figs" / "gallery.png").stat().st_size > 0
        assert (tmp_path / "figs" / "index.md").is_file()


@pytest.mark.slow
def test_the_installed_kernels_cache_outside_site_packages_and_uninstall_leaves_nothing(dist, tmp_path):
    """An installed samplab's compiled kernels cache in the user's folder
    (``SAMPLAB_CACHE_DIR`` here), not inside site-packages: pip's uninstall removes only
    what its RECORD lists, and caches left there once shadowed a reinstall (issue 36)."""
    _, wheel = dist
    venv = tmp_path / "venv"
    subprocess.run([sys.executable, "-m", "venv", str(venv)], check=True, capture_output=True)
    python = venv / "bin" / "python"
    subprocess.run([str(python), "-m", "pip", "install", "--no-deps", "--no-index", "--quiet",
                    str(wheel)], check=True, capture_output=True)
    purelib = Path(subprocess.run([str(python), "-c", "import sysconfig; print(sysconfig.get_paths()['purelib'])"],
                                  capture_output=True, text=True, check=True).stdout.strip())
    ours = {sysconfig.get_paths()["purelib"], sysconfig.get_paths()["platlib"]}
    (purelib / "samplab-test-dependencies.pth").write_text("\n".join(sorted(ours)) + "\n")
    cache = tmp_path / "cache"
    env = {k: v for k, v in os.environ.items() if k not in ("PYTHONPATH", "PYTHONHOME")}
    env.update(SAMPLAB_CACHE_DIR=str(cache), MPLBACKEND="Agg")
    render = ("import raytrace; raytrace.render('checker-front', 'jittered', 4, rng=0, "
              "engine='numba', workers=1)")
    done = subprocess.run([str(python), "-c", render], cwd=tmp_path, env=env, capture_output=True,
                          text=True, timeout=600)
    assert done.returncode == 0, done.stderr[-2000:]
    left = [str(p) for name in PACKAGES for p in (purelib / name).rglob("*")
            if p.suffix in (".nbi", ".nbc", ".stamp")]
    assert left == []
    assert list(cache.rglob("*.nbi")), "the kernels cached nowhere in SAMPLAB_CACHE_DIR"
    subprocess.run([str(python), "-m", "pip", "uninstall", "--yes", "--quiet", "samplab"],
                   check=True, capture_output=True)
    assert [name for name in PACKAGES if (purelib / name).exists()] == []
