"""A progress line (done / failed / total, ETA) from the jobs' markers, updated while a backend runs."""
import sys
import threading
import time

from . import layout


class Progress:
    """Counts markers every `interval` seconds in a thread; prints when the counts change."""

    def __init__(self, sweep, jobs, interval=1.0, stream=None):
        self.sweep, self.jobs, self.interval = sweep, jobs, interval
        self.stream = stream or sys.stderr
        self.started = time.time()
        self.initial_done = self._count()[0]
        self._last = None
        self._stop = threading.Event()
        self._thread = threading.Thread(target=self._loop, daemon=True)

    def _count(self):
        states = [layout.job_state(self.sweep, job) for job in self.jobs]
        return states.count("done"), states.count("failed")

    def line(self):
        done, failed = self._count()
        total = len(self.jobs)
        finished_now = done - self.initial_done + failed
        elapsed = time.time() - self.started
        remaining = total - done - failed
        eta = f", ETA {_duration(elapsed / finished_now * remaining)}" if finished_now > 0 and remaining else ""
        return f"swicp_sweep: {done}/{total} done, {failed} failed, {remaining} to go, {_duration(elapsed)}{eta}"

    def print_if_changed(self, final=False):
        text = self.line()
        counts = text.split(", ")[:3]
        if counts != self._last or final:
            self._last = counts
            tty = self.stream.isatty()
            self.stream.write(("\r" + text + "   " if tty else text + "\n") + ("\n" if tty and final else ""))
            self.stream.flush()

    def _loop(self):
        while not self._stop.wait(self.interval):
            self.print_if_changed()

    def __enter__(self):
        self.print_if_changed()
        self._thread.start()
        return self

    def __exit__(self, *exc):
        self._stop.set()
        self._thread.join()
        self.print_if_changed(final=True)


def _duration(seconds):
    seconds = int(round(seconds))
    return f"{seconds // 60}m{seconds % 60:02d}s" if seconds >= 60 else f"{seconds}s"
