"""Progress bars: tqdm on stderr, only on a terminal unless asked."""

import io

from analysis._progress import progress_bar


def test_progress_shows_only_on_a_terminal_unless_asked(monkeypatch):
    class Terminal(io.StringIO):
        def isatty(self):
            return True

    for stream, enabled, shown in ((io.StringIO(), None, False), (Terminal(), None, True),
                                   (io.StringIO(), True, True), (Terminal(), False, False)):
        monkeypatch.setattr("sys.stderr", stream)
        bar = progress_bar(3, enabled, label="work")
        assert bar.disable is not shown
        bar.update(3)
        bar.close()
    monkeypatch.setattr("sys.stderr", io.StringIO())
    bar = progress_bar(2, True, label="work")
    bar.delay = 0                          # draw at once: the bar goes to stderr
    bar.update(2)
    bar.refresh()
    bar.close()
    import sys
    assert "work" in sys.stderr.getvalue()
