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


@pytest.mark.parametrize("late", ["in the rename", "in the folder's fsync"])
def test_a_ctrl_c_as_a_file_is_put_in_place_never_leaves_it_unnamed(tmp_path, monkeypatch, late):
    """Under load a ^C once landed between the rename and the record: the interrupted
    `samplab figures` named spectra.png but not gallery.png, which was on disk."""
    import signal

    from analysis import _io

    class Interrupted(Exception):
        pass

    def interrupt(*_):
        raise Interrupted

    def rename_then_interrupt(source, target, real=os.replace):
        real(source, target)
        os.kill(os.getpid(), signal.SIGINT)

    def fsync_then_interrupt(folder):
        os.kill(os.getpid(), signal.SIGINT)

    if late == "in the rename":
        monkeypatch.setattr(_io.os, "replace", rename_then_interrupt)
    else:
        monkeypatch.setattr(_io, "_fsync_folder", fsync_then_interrupt)
    monkeypatch.setattr(_io, "written", [])
    previous = signal.signal(signal.SIGINT, interrupt)
    path = str(tmp_path / "gallery.png")
    try:
        with pytest.raises(Interrupted):
            with _io.atomic_path(path) as scratch:
                with open(scratch, "wb") as handle:
                    handle.write(b"figure")
    finally:
        signal.signal(signal.SIGINT, previous)
    assert os.path.exists(path) and _io.written == [path]
    assert [p.name for p in tmp_path.iterdir()] == ["gallery.png"]
