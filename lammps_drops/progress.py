"""A tqdm progress bar over simulation steps, shared by both engines."""
from __future__ import annotations


def progress_bar(total: int, desc: str, dt_us: float, enabled: bool):
    """(bar, update): ``update(step, wall_s)`` moves the bar to ``step`` and shows the simulated time."""
    from tqdm import tqdm

    bar = tqdm(total=total, desc=desc, unit="step", disable=not enabled, dynamic_ncols=True, leave=True)
    state = {"last": 0}

    def update(step: int, wall: float):
        bar.update(step - state["last"])
        state["last"] = step
        bar.set_postfix_str(f"t={step * dt_us:.4g} us")

    return bar, update
