"""Every input refused cleanly: one mutation anywhere in a preset's scenario tree either gives a run
folder or a ScenarioError that names the field; never another exception (issue: 'every bad input
refused').  The regressions below are the crashes seen before this test existed."""
from __future__ import annotations

import math
import re

import numpy as np
import pytest
import tomli_w
from hypothesis import HealthCheck, event, given, settings
from hypothesis import strategies as st

from lammps_drops.errors import ScenarioError
from lammps_drops.presets import preset
from lammps_drops.rundir import generate
from lammps_drops.scenario import Scenario

BASE = preset("water-coalescence").with_overrides({"numerics.particles": 4000, "run.end_time_us": 0.01}).to_dict()
#: a binary collision (the collision section instead of drops), coarse: 10 particles across
BINARY = preset("binary").with_overrides({"numerics.spacing_um": 30.0, "run.end_time_us": 5.0}).to_dict()
BASES = {"water-coalescence": BASE, "binary": BINARY}
BAD_VALUES = [None, float("nan"), float("inf"), -float("inf"), 0, 0.0, -1, -1.5, 1e300, -1e300, 2**63, -(2**63),
              "", "x", True, [], [1.0], {}, {"a": 1}]


def _paths(tree, prefix=""):
    """Every (path, container, key) of the tree, lists included (drops[0].centre_um[1])."""
    items = tree.items() if isinstance(tree, dict) else enumerate(tree)
    for k, v in items:
        path = (f"{prefix}.{k}" if prefix else k) if isinstance(tree, dict) else f"{prefix}[{k}]"
        yield path, tree, k
        if isinstance(v, (dict, list)):
            yield from _paths(v, path)


PATHS = [(name, p) for name, base in BASES.items() for p, _, _ in _paths(base)]


def _mutate(data, path, how, value):
    import copy

    data = copy.deepcopy(data)
    for p, container, key in _paths(data):
        if p == path:
            if how == "delete":
                if isinstance(container, dict):
                    del container[key]
                else:
                    container.pop(key)
            elif how == "unknown key":
                target = container[key] if isinstance(container[key], dict) else container
                if isinstance(target, dict):
                    target["no_such_field"] = 1
                else:  # an element of a list has no keys: a string in its place instead
                    container[key] = "no_such_field"
            else:
                container[key] = value
            return data
    raise AssertionError(path)


def _named(message: str, path: str) -> bool:
    """The error names the mutated field, a field of it, or (a deletion, an unknown key, a value
    that breaks a rule between fields) its section or a field the rule ties it to."""
    field = re.sub(r"\[\d+\]$", "", path)  # drops[0].centre_um[1] -> drops[0].centre_um
    section = field.rsplit(".", 1)[0] if "." in field else field
    leaf = field.rsplit(".", 1)[-1]
    return any(s in message for s in (field, section, leaf)) or "drops" in message and field.startswith("drops")


@st.composite
def mutations(draw):
    base, path = draw(st.sampled_from(PATHS))
    how = draw(st.sampled_from(["value", "value", "value", "delete", "unknown key"]))
    value = draw(st.sampled_from(BAD_VALUES)) if how == "value" else None
    toml = draw(st.booleans())
    return base, path, how, value, toml


@settings(max_examples=1000, deadline=None, suppress_health_check=[HealthCheck.function_scoped_fixture,
                                                                    HealthCheck.too_slow])
@given(case=mutations())
def test_any_mutation_generates_or_is_refused_naming_the_field(tmp_path_factory, case):
    base, path, how, value, toml = case
    data = _mutate(BASES[base], path, how, value)
    try:
        if toml:
            try:
                text = tomli_w.dumps(data)
            except (TypeError, ValueError):  # None, a mixed list: TOML cannot hold it; Python can
                text = None
            scenario = Scenario.from_toml(text) if text is not None else Scenario.from_dict(data)
        else:
            scenario = Scenario.from_dict(data)
        out = generate(scenario, tmp_path_factory.mktemp("m") / "run")
    except ScenarioError as exc:
        assert _named(str(exc), path), f"{base}: {path} ({how} {value!r}): {exc}"
        event(f"refused ({how})")
        return
    event(f"generated ({how})")
    assert (out / "in.lammps").is_file()


# ----------------------------------------------------------------------------- the crashes seen before

def _refused(data, *words):
    with pytest.raises(ScenarioError) as exc:
        generate(Scenario.from_dict(data), "/nonexistent/never-written")
    for w in words:
        assert w in str(exc.value), (w, str(exc.value))
    return str(exc.value)


@pytest.mark.parametrize("key", ["centre_um", "diameter_um"])
def test_a_drop_without_a_required_key_is_refused(key):
    """Was a TypeError from Drop(**d), with a traceback through the CLI."""
    data = _mutate(BASE, f"drops[0].{key}", "delete", None)
    _refused(data, f"drops[0].{key}", "required")


def test_an_absurd_drop_speed_is_refused_before_the_time_step():
    """speed_mps = 1e300 was a ZeroDivisionError in Scenario.steps."""
    data = _mutate(BASE, "drops[0].speed_mps", "value", 1e300)
    _refused(data, "drops[0].speed_mps", "<=")


def test_an_absurd_spacing_is_refused():
    """spacing_um = 1e300 was an OverflowError (spacing**3)."""
    data = _mutate(BASE, "numerics", "value", {**BASE["numerics"], "spacing_um": 1e300})
    data["numerics"].pop("particles", None)
    _refused(data, "numerics.spacing_um")


def test_an_eos_table_too_large_to_allocate_is_refused():
    """table_n = 2_000_000_000 allocated until the machine killed the process."""
    data = _mutate(BASE, "numerics.table_n", "value", 2_000_000_000)
    _refused(data, "numerics.table_n", "<=")


def test_too_many_steps_are_refused_with_the_limit():
    data = _mutate(BASE, "run.end_time_us", "value", 1e6)
    msg = _refused(data, "run.end_time_us", "steps")
    assert re.search(r"\d", msg)


def test_a_dump_larger_than_the_free_disk_is_refused(tmp_path, monkeypatch):
    """The dump's size (frames x particles x bytes a line) against the free space, before writing."""
    import shutil
    from collections import namedtuple

    Usage = namedtuple("Usage", "total used free")
    monkeypatch.setattr(shutil, "disk_usage", lambda p: Usage(10**9, 10**9 - 10**6, 10**6))  # 1 MB free
    sc = Scenario.from_dict(BASE)
    with pytest.raises(ScenarioError) as exc:
        generate(sc, tmp_path / "full")
    assert "run.dump_interval_us" in str(exc.value) and "free" in str(exc.value)
    assert not (tmp_path / "full" / "particles.data").exists()  # refused before anything was written


def test_cli_shows_no_traceback_for_a_drop_without_a_centre(tmp_path):
    import subprocess
    import sys

    data = _mutate(BASE, "drops[0].centre_um", "delete", None)
    (tmp_path / "bad.toml").write_text(tomli_w.dumps(data))
    r = subprocess.run([sys.executable, "-m", "lammps_drops.cli", "generate", str(tmp_path / "bad.toml"),
                        "-o", str(tmp_path / "out")], capture_output=True, text=True, timeout=120)
    assert r.returncode == 2
    assert "Traceback" not in r.stderr and "drops[0].centre_um" in r.stderr
