"""Progress over simulation steps, shared by both engines: a tqdm bar on a terminal; elsewhere
(stderr redirected to a file or a pipe) a log line at every tenth of the run, with the step,
the simulated time, the speed and the time left, so that a log holds about a dozen lines."""
from __future__ import annotations

import logging
import sys

log = logging.getLogger(__name__)

#: one log line per this fraction of the run when stderr is not a terminal
LOG_FRACTION = 0.1


def _is_terminal(stream) -> bool:
    try:
        return bool(stream.isatty())
    except (AttributeError, ValueError):
        return False


class _LogProgress:
    """The non-terminal reporter: ``update(step, wall_s)`` logs when a tenth of the run is crossed."""

    def __init__(self, total: int, desc: str, dt_us: float):
        self.total, self.desc, self.dt_us = max(int(total), 1), desc, dt_us
        self.next = 0.0
        self.first = None  # (step, wall) of the first update: the speed leaves out the setup

    def __call__(self, step: int, wall: float) -> None:
        if self.first is None:
            self.first = (step, wall)
        if step < self.next * self.total and step < self.total:
            return
        while self.next * self.total <= step:
            self.next += LOG_FRACTION
        s0, w0 = self.first
        rate = (step - s0) / (wall - w0) if wall > w0 and step > s0 else None
        eta = f"{(self.total - step) / rate:.0f} s left" if rate else "time left not known yet"
        speed = f"{rate:.3g} steps/s" if rate else "-"
        log.info("%s: step %d of %d (%.0f %%), t = %.4g us, %s, %s", self.desc, step, self.total,
                 100.0 * step / self.total, step * self.dt_us, speed, eta)

    def close(self) -> None:
        pass


def progress_bar(total: int, desc: str, dt_us: float, enabled: bool, stream=None):
    """(reporter, update): ``update(step, wall_s)`` reports the run at ``step``; ``reporter.close()``
    ends it.  A bar when ``stream`` (stderr) is a terminal, log lines otherwise, nothing if not
    ``enabled``."""
    stream = sys.stderr if stream is None else stream
    if enabled and not _is_terminal(stream):
        reporter = _LogProgress(total, desc, dt_us)
        return reporter, reporter
    from tqdm import tqdm

    bar = tqdm(total=total, desc=desc, unit="step", disable=not enabled, dynamic_ncols=True, leave=True, file=stream)
    state = {"last": 0}

    def update(step: int, wall: float):
        bar.update(step - state["last"])
        state["last"] = step
        bar.set_postfix_str(f"t={step * dt_us:.4g} us")

    return bar, update
