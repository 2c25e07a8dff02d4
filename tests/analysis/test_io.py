"""Written files: atomic, and with the permissions the user's umask gives."""

import os
import subprocess
import sys

import pytest


@pytest.mark.parametrize("umask, mode", [(0o022, 0o644), (0o002, 0o664), (0o077, 0o600)])
def test_written_files_follow_the_umask(tmp_path, umask, mode):
    """tempfile.mkstemp alone made every file 0600: nobody else on a shared lecture
    machine could read the figures."""
    script = ("import os, sys; os.umask(int(sys.argv[1], 8)); "
              "from analysis.cli import main; sys.exit(main(sys.argv[2:]))")
    for args in (["samples", "jittered", "--n", "4", "-o", str(tmp_path / "p.csv")],
                 ["render", "--scene", "checker-front", "--spp", "1", "-o", str(tmp_path / "r.png")]):
        out = subprocess.run([sys.executable, "-c", script, oct(umask), *args],
                             capture_output=True, text=True)
        assert out.returncode == 0, out.stderr
    for name in ("p.csv", "r.png"):
        assert os.stat(tmp_path / name).st_mode & 0o777 == mode, name
