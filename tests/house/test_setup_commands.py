"""The README's two set-up commands, read from the README, run in its order, again, and
in the other order, each sequence in a scratch copy of the checkout (issue 36).

CI runs ``make test`` on a fresh clone only, which once hid that ``make demo`` then
``make test`` broke the environment: numba had cached kernels inside site-packages,
pip's switch to the editable install left those folders behind, and they shadowed
samplab as empty namespace packages (48 failed tests, then ``ImportError: cannot import
name 'builtin_scenes' from 'raytrace' (unknown location)``).

The nested ``make test`` is the README's command as written; ``PYTEST_ADDOPTS`` names a
few test files, so it runs a sample of the suite (imports, the compiled kernels, the
console script) rather than the suite inside itself.
"""

from __future__ import annotations

import os
import re
import shutil
import subprocess
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[2]
PACKAGES = ("samplers", "raytrace", "analysis")
# a sample that imports all three packages, compiles kernels and runs the console script
SAMPLE = "tests/samplers/test_kernel_cache.py tests/analysis/test_cli_raytrace.py::test_scenes_lists_the_builtins tests/analysis/test_cli_raytrace.py::test_render_resolution_and_engine_flags"


def readme_setup_commands():
    """The commands of the README's "Two commands" block, in its order."""
    text = (ROOT / "README.md").read_text()
    section = text.split("## Two commands", 1)[1]
    block = re.search(r"```sh\n(.*?)```", section, re.S).group(1)
    return [line.split("#", 1)[0].strip() for line in block.splitlines() if line.split("#", 1)[0].strip()]


def test_the_readme_names_the_two_commands():
    assert readme_setup_commands() == ["make demo", "make test"]


def _scratch_copy(destination):
    """The checkout's tracked files (as a clone has them, with this tree's edits)."""
    names = subprocess.run(["git", "ls-files", "-z"], cwd=ROOT, capture_output=True,
                           check=True).stdout.decode().split("\0")
    for name in filter(None, names):
        if (ROOT / name).is_file():
            (destination / name).parent.mkdir(parents=True, exist_ok=True)
            shutil.copy2(ROOT / name, destination / name)
    return destination


def _environment(cache):
    env = {k: v for k, v in os.environ.items()
           if k not in ("PYTHONPATH", "PYTHONHOME", "VIRTUAL_ENV", "MAKEFLAGS", "MFLAGS", "MAKELEVEL")
           and not k.startswith("PYTEST_XDIST")}       # this run's worker, not the nested run's
    # the outer venv's bin first on PATH would give the nested make its python3
    env["PATH"] = os.pathsep.join(p for p in env.get("PATH", "").split(os.pathsep)
                                  if not p.startswith(str(ROOT / ".venv")))
    # PYTEST_WORKERS: the nested run of three tests on one process (make test's default
    # spreads the suite over every core: two more numba start-ups for three tests)
    env.update(SAMPLAB_CACHE_DIR=str(cache), PYTEST_ADDOPTS=f"-p no:cacheprovider {SAMPLE}",
               MPLBACKEND="Agg", PYTEST_WORKERS="")
    return env


def _run(command, folder, env):
    done = subprocess.run(command, shell=True, cwd=folder, env=env, capture_output=True,
                          text=True, timeout=1800)
    assert done.returncode == 0, f"{command} in {folder}:\n{done.stdout[-3000:]}\n{done.stderr[-3000:]}"
    return done


def _site_packages(clone):
    python = clone / ".venv" / "bin" / "python"
    return Path(subprocess.run([str(python), "-c", "import sysconfig; print(sysconfig.get_paths()['purelib'])"],
                               capture_output=True, text=True, check=True).stdout.strip())


def _no_caches_in(site):
    """Compiled-kernel caches or their stamps anywhere in samplab's installed folders."""
    return [str(p) for name in PACKAGES for p in (site / name).rglob("*")
            if p.suffix in (".nbi", ".nbc", ".stamp")]


def _works_from_elsewhere(clone, env, tmp_path):
    elsewhere = tmp_path / "elsewhere"
    elsewhere.mkdir(exist_ok=True)
    done = _run(f"{clone / '.venv' / 'bin' / 'samplab'} scenes", elsewhere, env)
    assert "checker-front" in done.stdout


@pytest.mark.slow
def test_the_setup_commands_work_in_either_order_repeatedly(tmp_path):
    """Each order twice on a fresh copy of the checkout, the README's first. Both copies
    sit at one path and share one kernel cache (SAMPLAB_CACHE_DIR), as a user's second
    clone of the same sources would: the README's order starts cold and compiles for
    both installs (the copy in site-packages, then the editable one), which is where
    the caches could land in the wrong place; the other order then finds the editable
    install's kernels compiled (37 of its 100 s were compiling them again)."""
    cache = tmp_path / "kernel-cache"
    env = _environment(cache)
    for order in ("readme", "reversed"):
        clone = tmp_path / "clone"
        if clone.exists():
            shutil.rmtree(clone)
        _setup_commands_in_order(order, _scratch_copy(clone), env, tmp_path)
        if order == "readme":
            # the kernels cached where SAMPLAB_CACHE_DIR says, not in the checkout or the venv
            assert list(cache.rglob("*.nbi")), "no kernel was cached in SAMPLAB_CACHE_DIR"
        assert not list(clone.rglob("*.nbi"))


def _setup_commands_in_order(order, clone, env, tmp_path):
    commands = readme_setup_commands()
    if order == "reversed":
        commands = commands[::-1]
    outputs = []
    for command in commands + commands:           # each order twice, on the same clone
        outputs.append(_run(command, clone, env).stdout)
        _works_from_elsewhere(clone, env, tmp_path)
        assert _no_caches_in(_site_packages(clone)) == [], order
    demo = outputs[commands.index("make demo")]
    assert "jittered" in demo and "uniform" in demo
    assert "passed" in outputs[commands.index("make test")]
    if order == "reversed":
        # an editable install made by hand (no stamp of make test's) is kept by make demo,
        # not replaced by a copy of the checkout
        (clone / ".venv" / ".installed").unlink()
        done = _run("make demo", clone, env)
        assert "installed editable" in done.stdout and "pip install" not in done.stdout
        assert _run(f"{clone / '.venv' / 'bin' / 'python'} -I -c 'import raytrace; print(raytrace.__file__)'",
                    tmp_path, env).stdout.startswith(str(clone / "raytrace"))
    if order == "readme":
        # pip's uninstall leaves nothing of samplab behind, after the kernels ran
        site = _site_packages(clone)
        _run(f"{clone / '.venv' / 'bin' / 'python'} -m pip uninstall --quiet --yes samplab", clone, env)
        assert [name for name in PACKAGES if (site / name).exists()] == []


def test_an_old_install_s_debris_is_cleaned_by_the_makefile(tmp_path):
    """A venv broken by an older samplab (kernel caches left in site-packages as empty
    namespace folders) is repaired by the next make: the Makefile removes such folders."""
    makefile = (ROOT / "Makefile").read_text()
    assert makefile.count("@$(SITE_DEBRIS)") >= 3
    site = tmp_path / "site"
    (site / "raytrace" / "__pycache__").mkdir(parents=True)
    (site / "raytrace" / "__pycache__" / "kernel.nbi").write_bytes(b"old machine code")
    (site / "samplers").mkdir()
    (site / "samplers" / "__init__.py").write_text("")     # a real package: kept
    recipe = re.search(r"SITE_DEBRIS = (.*?)\n\n", makefile, re.S).group(1).replace("\\\n", "\n")
    script = re.sub(r"site=\$\$\(.*?'\);", f"site={site};", recipe, count=1, flags=re.S)
    subprocess.run(["bash", "-c", script.replace("$$", "$")], check=True, capture_output=True)
    assert not (site / "raytrace").exists() and (site / "samplers" / "__init__.py").exists()
