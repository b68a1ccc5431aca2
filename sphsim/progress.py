"""Watching a run: a progress bar on a terminal, nothing (the loop logs lines) otherwise."""

from __future__ import annotations

import contextlib
import sys


@contextlib.contextmanager
def make_progress(end_time: float, quiet: bool):
    if quiet or not sys.stderr.isatty():
        yield None
        return
    from rich.progress import BarColumn, Progress, TextColumn, TimeRemainingColumn

    with Progress(TextColumn("t = {task.completed:.4g} / {task.total:g} s"), BarColumn(),
                  TextColumn("{task.fields[rate]:.1f} steps/s"), TimeRemainingColumn(),
                  transient=False) as bar:
        task = bar.add_task("run", total=end_time, rate=0.0)
        state = {"steps0": None, "last": 0.0}

        def update(st, wall):
            if state["steps0"] is None:
                state["steps0"] = (st.step, wall)
            if wall - state["last"] < 0.2:
                return
            state["last"] = wall
            s0, w0 = state["steps0"]
            rate = (st.step - s0) / max(wall - w0, 1e-9)
            bar.update(task, completed=min(st.t, end_time), rate=rate)

        yield update
