"""Random scenarios thrown at the validator: accepted and run a few steps, or a ScenarioError."""
from __future__ import annotations

import pytest
from hypothesis import HealthCheck, event, given, settings
from hypothesis import strategies as st

from lammps_drops.engine.runner import run_folder
from lammps_drops.errors import ScenarioError
from lammps_drops.rundir import generate
from lammps_drops.scenario import Scenario

number = st.one_of(st.floats(-50, 50), st.sampled_from([float("nan"), float("inf")]), st.integers(-5, 50),
                   st.text(max_size=3), st.none())
vec = st.one_of(st.lists(st.floats(-20, 20), min_size=0, max_size=4), number)


def mostly(draw, valid, wild):
    """A valid value nine times in ten, else a wild one: the validator is probed at every depth."""
    return draw(wild) if draw(st.integers(0, 9)) == 0 else draw(valid)


@st.composite
def scenarios(draw):
    drops = []
    for k in range(mostly(draw, st.integers(1, 2), st.integers(0, 3))):
        centre = st.tuples(st.just(15.0 * k), st.floats(-1, 1), st.floats(-1, 1))
        d = {"centre_um": mostly(draw, centre, vec), "diameter_um": mostly(draw, st.floats(6, 12), number)}
        if draw(st.booleans()):
            d["velocity_mps"] = mostly(draw, st.tuples(*[st.floats(-20, 20)] * 3), vec)
        else:
            d["towards_um"], d["speed_mps"] = mostly(draw, st.just((7.5, 0.0, 0.0)), vec), mostly(draw, st.floats(0, 30), number)
        if draw(st.integers(0, 9)) == 0:
            d[draw(st.sampled_from(["colour", "radius_um"]))] = 1
        drops.append(d)
    numerics = {"spacing_um": mostly(draw, st.floats(0.7, 1.3), number),
                "kernel": mostly(draw, st.sampled_from(["cubic", "wendland"]), st.sampled_from(["lucy", "gauss", 3])),
                "pair_style": mostly(draw, st.just("tabeos"), st.sampled_from(["sph/taitwater", "sph/lj"])),
                "cfl": mostly(draw, st.floats(0.05, 1.0), number)}
    material = {"eos": mostly(draw, st.sampled_from(["paper", "tait", "shock-mg"]), st.sampled_from(["ideal", 1]))}
    return {"name": mostly(draw, st.just("p"), st.sampled_from(["p q", "", 3])), "drops": drops,
            "numerics": numerics, "material": material,
            "run": {"end_time_us": mostly(draw, st.floats(1e-4, 1e-3), number)}}


@pytest.mark.slow
@settings(max_examples=150, deadline=None, suppress_health_check=[HealthCheck.function_scoped_fixture])
@given(data=scenarios())
def test_validator_accepts_and_runs_or_refuses(tmp_path_factory, data):
    try:
        s = Scenario.from_dict(data)
    except ScenarioError as exc:
        event(f"refused: {str(exc).split(':')[0][:40]}")
        return
    event("accepted and ran")
    # accepted: it must generate and run (at most a few steps of a small system)
    s = s.with_overrides({"run.end_time_us": 3 * s.timestep().dt_us, "run.dump_interval_us": 3 * s.timestep().dt_us})
    out = generate(s, tmp_path_factory.mktemp("prop"))
    run_folder(out, progress=False)
