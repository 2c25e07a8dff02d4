"""What ``-o`` does to what is already there (issue 24): nothing destroyed.

Measured before: ``-o /dev/null`` (as root) replaced the device by a regular file, a
FIFO was replaced and its reader got nothing, a symlink was replaced instead of its
target written, a 0600 file came back 0644, and an unwritable folder was found after
all the work, named by the hidden temporary file.
"""

from __future__ import annotations

import os
import stat
import subprocess
import threading

import pytest

from analysis._io import atomic_open, atomic_path, check_output, write_text
import samplab_runner
from samplab_runner import samplab


def points_command(path):
    return ["samples", "jittered", "--n", "16", "--seed", "1", "-o", str(path)]


def test_a_new_file_follows_the_umask_and_an_old_one_keeps_its_mode(tmp_path):
    new = tmp_path / "new.csv"
    assert samplab(*points_command(new)).returncode == 0
    assert stat.S_IMODE(new.stat().st_mode) == 0o666 & ~_umask()
    old = tmp_path / "old.csv"
    old.write_text("x")
    os.chmod(old, 0o600)
    assert samplab(*points_command(old)).returncode == 0
    assert stat.S_IMODE(old.stat().st_mode) == 0o600 and old.read_text().count("\n") == 16
    os.chmod(old, 0o750)
    write_text(str(old), "again\n")
    assert stat.S_IMODE(old.stat().st_mode) == 0o750


def _umask():
    mask = os.umask(0)
    os.umask(mask)
    return mask


def test_a_symlink_is_followed_and_stays_a_link(tmp_path):
    target = tmp_path / "real.csv"
    target.write_text("old\n")
    link = tmp_path / "link.csv"
    link.symlink_to(target)
    assert samplab(*points_command(link)).returncode == 0
    assert link.is_symlink() and os.readlink(link) == str(target)
    assert target.read_text().count("\n") == 16
    chain = tmp_path / "chain.csv"                      # a link to a link
    chain.symlink_to(link)
    write_text(str(chain), "through two links\n")
    assert chain.is_symlink() and link.is_symlink()
    assert target.read_text() == "through two links\n"
    dangling = tmp_path / "dangling.csv"                # a link to a file not yet made
    dangling.symlink_to(tmp_path / "made.csv")
    write_text(str(dangling), "made\n")
    assert dangling.is_symlink() and (tmp_path / "made.csv").read_text() == "made\n"


def test_a_hard_linked_file_is_written_in_place(tmp_path):
    first = tmp_path / "a.csv"
    first.write_text("old\n")
    second = tmp_path / "b.csv"
    os.link(first, second)
    write_text(str(first), "new\n")
    assert second.read_text() == "new\n" and os.stat(first).st_ino == os.stat(second).st_ino


def test_a_character_device_is_written_not_replaced():
    before = os.stat("/dev/null")
    out = samplab(*points_command("/dev/null"))
    assert out.returncode == 0, out.stderr
    after = os.stat("/dev/null")
    assert stat.S_ISCHR(after.st_mode) and after.st_rdev == before.st_rdev
    assert stat.S_IMODE(after.st_mode) == stat.S_IMODE(before.st_mode)
    assert not [n for n in os.listdir("/dev") if n.startswith(".samplab-")]


def test_dev_stdout_and_dash_write_to_standard_output(tmp_path):
    for target in ("/dev/stdout", "-"):              # /dev/stdout: the process's own fd 1
        out = samplab_runner.samplab_process(*points_command(target), cwd=tmp_path)
        assert out.returncode == 0, out.stderr
        assert out.stdout.count("\n") == 16 and all(len(r.split(",")) == 2 for r in out.stdout.split())
        assert os.listdir(tmp_path) == []
    out = samplab("samples", "jittered", "--n", "4", "--format", "json", "-o", "-")
    assert out.returncode == 0 and out.stdout.startswith("[[")


def test_a_fifo_reader_gets_the_whole_output(tmp_path):
    fifo = tmp_path / "pipe.csv"
    os.mkfifo(fifo)
    received = []
    reader = threading.Thread(target=lambda: received.append(fifo.read_text()), daemon=True)
    reader.start()
    out = samplab(*points_command(fifo))
    reader.join(timeout=60)
    assert out.returncode == 0, out.stderr
    assert stat.S_ISFIFO(os.stat(fifo).st_mode)
    assert received and received[0].count("\n") == 16
    assert sorted(os.listdir(tmp_path)) == ["pipe.csv"]


def test_binary_outputs_refuse_stdout_by_name(tmp_path):
    for args in (["render", "--scene", "checker-front", "-o", "-"],
                 ["samples", "jittered", "--n", "4", "--format", "npy", "-o", "-"]):
        out = samplab(*args, cwd=tmp_path)
        assert out.returncode == 2 and len(out.stderr.strip().splitlines()) == 1
        assert "-o" in out.stderr and "Traceback" not in out.stderr


@pytest.fixture
def locked_folder(tmp_path):
    """A folder nobody may write in, root included (the immutable attribute), or a skip."""
    folder = tmp_path / "locked"
    folder.mkdir()
    made = subprocess.run(["chattr", "+i", str(folder)], capture_output=True)
    if made.returncode != 0:
        if os.geteuid() == 0:
            pytest.skip(f"chattr +i is not available here: {made.stderr.decode().strip()}")
        os.chmod(folder, 0o500)             # not root: a folder without write permission
    yield folder
    subprocess.run(["chattr", "-i", str(folder)], capture_output=True)
    os.chmod(folder, 0o700)


def test_an_unwritable_folder_is_refused_before_work_naming_the_path_given(locked_folder, monkeypatch):
    given = os.path.join(os.path.relpath(locked_folder), "t.md")
    with pytest.raises(ValueError, match="cannot write in the folder") as info:
        check_output(given)
    assert repr(given) in str(info.value) and ".samplab-" not in str(info.value)

    import analysis.table
    from analysis.cli import main

    def no_work(*args, **kwargs):
        raise AssertionError("the table was computed before the output was checked")

    monkeypatch.setattr(analysis.table, "error_table", no_work)
    assert main(["table", "--scene", "checker-front", "-o", str(locked_folder / "t.md")]) == 2


@pytest.mark.parametrize("make, message", [
    (lambda p: p.mkdir(), "is a folder"),
    (lambda p: None, None),                                        # a new file: fine
    (lambda p: (p.write_text("x"), os.chmod(p, 0o444)) if os.geteuid() else pytest.skip("root writes 0444"),
     "is not writable"),
])
def test_check_output_names_what_is_wrong(tmp_path, make, message):
    path = tmp_path / "out.csv"
    make(path)
    if message is None:
        check_output(str(path))
        assert not path.exists() and os.listdir(tmp_path) == []    # the probe left nothing
    else:
        with pytest.raises(ValueError, match=message):
            check_output(str(path))


def test_a_missing_folder_and_a_file_as_folder_are_named(tmp_path):
    (tmp_path / "file").write_text("x")
    with pytest.raises(ValueError, match="does not exist"):
        check_output(str(tmp_path / "nowhere" / "p.csv"))
    with pytest.raises(ValueError, match="is not a folder"):
        check_output(str(tmp_path / "file" / "p.csv"))


def test_a_failed_write_leaves_the_old_file_and_no_temporary(tmp_path):
    path = tmp_path / "keep.csv"
    path.write_text("precious\n")
    with pytest.raises(RuntimeError):
        with atomic_open(str(path)) as handle:
            handle.write("half")
            raise RuntimeError("the work failed")
    assert path.read_text() == "precious\n" and os.listdir(tmp_path) == ["keep.csv"]


def test_write_errors_name_the_path_given_not_the_temporary(tmp_path):
    path = str(tmp_path / "x.npy")
    with pytest.raises(OSError) as info:
        with atomic_path(path) as tmp:
            os.rmdir(tmp)                   # a write that fails with the temporary's name
    assert info.value.filename == path


def test_a_sweep_output_is_checked_before_any_case_runs(tmp_path):
    (tmp_path / "out.csv").mkdir()
    (tmp_path / "s.toml").write_text('name = "s"\ntrials = 2\noutput = "out.csv"\n'
                                     'integrands = ["disk"]\nsamplers = ["uniform"]\nspp = [4]\n')
    out = samplab("sweep", str(tmp_path / "s.toml"), "--no-progress")
    assert out.returncode == 2 and "is a folder" in out.stderr and "output" in out.stderr
    assert len(out.stderr.strip().splitlines()) == 1
    assert not (tmp_path / "out.csv.parts").exists()
