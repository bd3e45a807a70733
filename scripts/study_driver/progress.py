"""Progress of a study across its cases: done (ran, reused, failed),
running, queued, and the time left estimated from the measured case
times."""
import time


def _duration(seconds):
    seconds = max(0., seconds)
    if seconds < 90:
        return f"{seconds:.0f} s"
    if seconds < 5400:
        return f"{seconds / 60:.0f} min"
    return f"{seconds / 3600:.1f} h"


class Progress:
    """Counts the cases of a study as the engine reports them.

    planned() adds cases still to be submitted (a bisection's later rounds),
    started() and finished() follow each case; line() is the one-line
    summary printed after each case and as a heartbeat. The time left is
    (queued x mean + the rest of the running cases) / concurrency, with the
    mean over the cases that ran in this invocation."""

    def __init__(self, name, concurrency, stream):
        self.name, self.concurrency, self.stream = name, concurrency, stream
        self.t0 = time.time()
        self.done = self.failed = self.reused = 0
        self.queued, self.future = 0, 0
        self.running = {}          # case name -> start time
        self.times = []

    def planned(self, n):
        self.future = max(0, n)

    def queue(self, n=1):
        self.queued += n

    def started(self, case):
        if case not in self.running:
            self.running[case] = time.time()
            self.queued = max(0, self.queued - 1)

    def finished(self, case, row):
        start = self.running.pop(case, None)
        if start is None:
            self.queued = max(0, self.queued - 1)
        self.done += 1
        status = row.get("status")
        if status == "reused":
            self.reused += 1
        elif status in ("failed", "interrupted"):
            self.failed += status == "failed"
        if status == "ran":
            wall = row.get("wall_time_s")
            self.times.append(float(wall) if isinstance(wall, (int, float))
                              else time.time() - (start or time.time()))

    def reused_now(self, n):
        """n cases found finished without running them."""
        self.done += n
        self.reused += n

    def time_left(self):
        if not self.times:
            return None
        mean = sum(self.times) / len(self.times)
        now = time.time()
        rest = sum(max(mean - (now - t), 0.) for t in self.running.values())
        work = (self.queued + self.future) * mean + rest
        slots = max(1, min(self.concurrency,
                           self.queued + self.future + len(self.running)))
        return work / slots

    def line(self):
        left = self.time_left()
        parts = [f"{self.done} done"]
        if self.reused or self.failed:
            parts[0] += f" ({self.reused} reused, {self.failed} failed)"
        parts.append(f"{len(self.running)} running")
        parts.append(f"{self.queued + self.future} queued")
        text = (", ".join(parts) +
                f"; {_duration(time.time() - self.t0)} so far")
        if left is not None:
            text += f", about {_duration(left)} left"
        return text

    def say(self, text):
        print(f"[{self.name}] {text}", file=self.stream, flush=True)
