"""Binary collisions by their experimental parameters (issue 18): the collision section, the
binary preset, and the outcome rule on constructed cases."""
from __future__ import annotations

import math

import numpy as np
import pytest

from lammps_drops import Scenario, preset
from lammps_drops.analysis.regime import classify_binary, largest_pass_um, main_drops, split_frame
from lammps_drops.errors import ScenarioError


@pytest.mark.parametrize("we, b, ratio", [(40.0, 0.0, 1.0), (20.0, 0.5, 1.0), (34.7, 0.0, 0.5), (80.0, 0.9, 0.75)])
def test_collision_makes_the_drops_of_its_parameters(we, b, ratio):
    sc = preset("binary").with_overrides({"collision.we": we, "collision.b": b, "collision.ratio": ratio})
    small, large = sc.drops
    ds, dl = small.diameter_um, large.diameter_um
    assert ds == pytest.approx(ratio * 300.0) and dl == 300.0
    m = np.array([ds**3, dl**3])
    x, v = np.array([small.centre_um, large.centre_um]), np.array([small.velocity_mps, large.velocity_mps])
    # centre of mass at the origin and at rest (round-off of 150 um and 3 m/s)
    assert np.allclose(m @ x / m.sum(), 0.0, atol=1e-12) and np.allclose(m @ v / m.sum(), 0.0, atol=1e-14)
    U = np.linalg.norm(v[0] - v[1])
    assert 1.0 * U**2 * ds / 72.0 == pytest.approx(we, rel=1e-12)  # We = rho U^2 d_s / sigma, micro units
    offset = abs(x[0, 1] - x[1, 1])
    assert offset / (0.5 * (ds + dl)) == pytest.approx(b, abs=1e-12)  # B, normal to U (along y)
    # surfaces one spacing apart along x before contact: |dx| = sqrt(S^2 - offset^2) + spacing
    assert abs(x[1, 0] - x[0, 0]) == pytest.approx(math.sqrt((0.5 * (ds + dl)) ** 2 - offset**2) + sc.numerics.spacing_um)
    # and the reduced sound speed follows We ('auto': 10 x U, up to 10 m/s)
    assert sc.material.sound_speed_mps == 10.0 * math.ceil(U - 1e-9)


def test_binary_runs_three_capillary_times_of_the_larger_drop():
    """The preset's end is 3 sqrt(rho d_l^3 / sigma) of the larger drop at any ratio: at Delta 0.5
    2^1.5 = 2.83 times three of the smaller drop's; equal drops keep the end (and hash) they had."""
    from lammps_drops.presets import binary

    t_cap_large = math.sqrt(1.0 * 300.0**3 / 72.0)    # rho0 1 pg/um^3, sigma 72 pg/us^2: 612.4 us
    for ratio in (1.0, 0.5, 0.75):
        assert binary(ratio=ratio).run.end_time_us == pytest.approx(3.0 * t_cap_large, rel=1e-12)
    assert "of the larger drop" in binary(ratio=0.5).description and "larger" not in binary().description


def test_collision_round_trips_through_toml_keeping_auto():
    sc = preset("binary").with_overrides({"collision.we": 60.0})
    text = sc.to_toml()
    assert 'sound_speed_mps = "auto"' in text and "[collision]" in text and "[[drops]]" not in text
    back = Scenario.from_toml(text)
    assert back.content_hash() == sc.content_hash() and back.drops == sc.drops


@pytest.mark.parametrize("ppd, we", [(32, 20.0), (48, 40.0), (32, 10.0)])
def test_collision_oh_counts_the_artificial_viscosity_in_the_runs_oh(ppd, we):
    """collision.oh sets the physical viscosity to what the artificial one leaves of the target:
    the run's effective Oh is the target (round-off), its physical viscosity below water's; the
    setting follows a changed resolution and survives TOML; without it the hash is the old one."""
    sc = preset("binary").with_overrides({"collision.we": we, "numerics.spacing_um": 300.0 / ppd})
    target = 0.0068   # water at 300 um: 1 mPa s / sqrt(1000 kg/m^3 x 0.072 N/m x 300 um) = 0.0068
    t = sc.with_overrides({"collision.oh": target})
    mu = t.viscosities_mpas()
    assert t.ohnesorge()["effective"] == pytest.approx(target, rel=1e-12)
    assert mu["artificial"] == sc.viscosities_mpas()["artificial"] > 0   # the same numerics
    assert 0 < mu["physical"] == pytest.approx(target * math.sqrt(1.0 * 72.0 * 300.0) - mu["artificial"], rel=1e-12)
    back = Scenario.from_toml(t.to_toml())
    assert back.content_hash() == t.content_hash() != sc.content_hash()
    assert "oh" not in sc.to_dict_for_hash()["collision"]
    finer = t.with_overrides({"numerics.spacing_um": 300.0 / (2 * ppd)})
    assert finer.ohnesorge()["effective"] == pytest.approx(target, rel=1e-12)
    assert finer.viscosities_mpas()["physical"] > mu["physical"]   # half the artificial viscosity


def test_collision_oh_below_the_artificial_viscositys_own_is_refused():
    sc = preset("binary").with_overrides({"collision.we": 20.0})
    own = sc.viscosities_mpas()["artificial"] / math.sqrt(1.0 * 72.0 * 300.0)
    with pytest.raises(ScenarioError, match=r"collision\.oh.*must be > "):
        sc.with_overrides({"collision.oh": 0.9 * own})
    with pytest.raises(ScenarioError, match=r"collision\.oh"):
        sc.with_overrides({"collision.oh": -0.1})


@pytest.mark.parametrize("change, field", [({"collision.b": 1.0}, "collision.b"), ({"collision.ratio": 1.5}, "collision.ratio"),
                                           ({"material.surface_tension_npm": 0.0}, "collision.we"),
                                           ({"collision.we": -1.0}, "collision.we")])
def test_bad_collisions_are_refused_naming_the_field(change, field):
    with pytest.raises(ScenarioError, match=field.replace(".", r"\.")):
        preset("binary").with_overrides(change)


def _passed(along, impact=(3.0, 0.0, 0.0), mean_radius=100.0):
    """largest_pass_um over the mean radius for the liquids' relative position given per frame along
    the impact (``along``, in mean radii), with a sideways part that must not count."""
    u0 = np.asarray(impact, float)
    e = u0 / np.linalg.norm(u0)
    side = np.cross(e, [0.0, 0.0, 1.0])
    x = np.array([(a * e + 3.0 * side) * mean_radius for a in along])
    return largest_pass_um(impact, x) / mean_radius


def _outcome(masses, small_counts, along=(-2.0, -0.5, 0.3), impact=(3.0, 0.0, 0.0), small_mass=1000.0):
    """classify_binary's regime for the liquids' relative positions ``along`` (see _passed)."""
    return classify_binary(masses_pg=masses, small_counts=small_counts, small_drop_mass_pg=small_mass,
                           largest_pass_radii=_passed(along, impact)).regime


def test_pass_measure_reads_the_largest_pass_along_the_impact():
    # the largest pass counts, not the last frame's; the sideways part (3 mean radii) does not count
    assert _passed((-2.0, 1.3, 0.4)) == pytest.approx(1.3, rel=1e-12)
    # the impact direction is read from the impact velocity, whichever way it points
    assert _passed((-2.0, 0.5), impact=(0.0, -2.0, 0.0)) == pytest.approx(0.5, rel=1e-12)
    with pytest.raises(ValueError, match="impact_velocity_mps"):
        largest_pass_um((0.0, 0.0, 0.0), [[-200.0, 0.0, 0.0]])
    with pytest.raises(ValueError, match="no frames"):
        largest_pass_um((1.0, 0.0, 0.0), np.zeros((0, 3)))


def test_the_pass_counts_up_to_the_split_only():
    """After the merged drop split, p grows as the main drops fly apart (by their separation times
    the difference of their shares of the smaller drop's particles, once the labels are mixed): a
    longer run must not name the same split otherwise, so the pass counts up to the split."""
    # two drops, one merged drop, then two main drops again (with a satellite) from frame 3
    mains = [2, 1, 1, 2, 2, 2]
    assert split_frame(mains) == 3
    along = (-2.0, 0.1, 0.3, 0.4, 0.9, 1.6)    # a merged drop that turned, split at 0.4, then flew apart
    assert _passed(along) == pytest.approx(1.6, rel=1e-12)
    u0 = np.array([3.0, 0.0, 0.0])
    x = np.array([[a * 100.0, 300.0, 0.0] for a in along])
    assert largest_pass_um(u0, x, upto=split_frame(mains)) / 100.0 == pytest.approx(0.4, rel=1e-12)
    assert classify_binary(masses_pg=[1000.0, 1000.0], small_counts=[550, 450], small_drop_mass_pg=1000.0,
                           largest_pass_radii=largest_pass_um(u0, x, upto=3) / 100.0).regime == "reflexive separation"
    # a graze that passed by 1.5 mean radii while still one body, then split: stretching at any length
    assert largest_pass_um(u0, np.array([[a * 100.0, 0, 0] for a in (-2.0, 0.5, 1.5, 1.2, 2.0)]), upto=3) == 150.0
    # never merged (two main drops in every frame), or never split: no split, every frame counts
    assert split_frame([2, 2, 2, 2]) is None and split_frame([2, 1, 1, 1]) is None
    assert largest_pass_um(u0, x, upto=None) == pytest.approx(160.0, rel=1e-12)
    assert split_frame([1, 1, 2]) == 2       # merged from the first frame: split at the first with two
    with pytest.raises(ValueError, match="no frames"):
        split_frame([])
    with pytest.raises(ValueError, match="upto = 6"):
        largest_pass_um(u0, x, upto=6)
    # main drops: at least half the smaller drop's mass, exactly half included
    assert main_drops([500.0, 1500.0, 499.0], 1000.0).tolist() == [0, 1]


def test_outcome_rule_on_constructed_cases():
    # one merged drop with two satellites below half the smaller drop's mass
    assert _outcome([1980.0, 10.0, 10.0], [990, 5, 5]) == "coalescence"
    # nothing holds half the smaller drop: disintegration
    assert _outcome([400.0, 400.0, 400.0, 400.0, 400.0], [200] * 5) == "disintegration"
    # two main drops whose liquids never passed each other (head on, back where they came from): reflexive
    assert _outcome([1000.0, 1000.0], [950, 50], along=(-2.0, -0.2, -1.5)) == "reflexive separation"
    # ... or passed by less than a mean radius, as a merged drop that turned before it split: reflexive
    assert _outcome([1000.0, 1000.0], [520, 480], along=(-2.0, 0.1, 0.5, 0.0)) == "reflexive separation"
    # ... and liquids that went past each other by more: stretching, whatever the main drops hold
    assert _outcome([1000.0, 1000.0], [520, 480], along=(-2.0, 0.5, 2.5)) == "stretching separation"
    # the largest pass counts, not the last frame's
    assert _outcome([1000.0, 1000.0], [950, 50], along=(-2.0, 1.3, 0.4)) == "stretching separation"
    # with a satellite between them it is still a separation of two main drops
    assert _outcome([990.0, 990.0, 20.0], [970, 20, 10], along=(-2.0, 3.0)) == "stretching separation"
    # exactly half the smaller drop's mass counts as a main drop
    assert _outcome([500.0, 1500.0], [400, 100], along=(-2.0, -1.0)) == "reflexive separation"
    # just below and just above PASS_RADII
    assert _outcome([1000.0, 1000.0], [950, 50], along=(-2.0, 0.99)) == "reflexive separation"
    assert _outcome([1000.0, 1000.0], [950, 50], along=(-2.0, 1.01)) == "stretching separation"
    # the impact direction is read from the impact velocity, whichever way it points
    assert _outcome([1000.0, 1000.0], [950, 50], along=(-2.0, 2.0), impact=(0.0, -2.0, 0.0)) == \
        "stretching separation"
    assert _outcome([1000.0, 1000.0], [950, 50], along=(-2.0, 0.5), impact=(0.0, -2.0, 0.0)) == \
        "reflexive separation"


def test_pressure_floor_auto_is_the_impacts_dynamic_pressure_and_round_trips():
    """numerics.pressure_floor_kpa = 'auto': the EOS's tension limit is -rho0 U^2, U the largest
    expected speed (here the impact's relative speed), following a changed We; TOML keeps 'auto';
    without the field the scenario's dict (and so its hash) has no trace of it."""
    from lammps_drops.eos import TensionLimitedEOS

    t = preset("binary").with_overrides({"collision.we": 40.0, "collision.b": 0.59})   # the preset's: 'auto'
    sc = Scenario.from_toml(t.to_toml().replace('pressure_floor_kpa = "auto"\n', ""))
    assert "pressure_floor_kpa" not in sc.to_dict_for_hash()["numerics"] and sc.pressure_floor_kpa() is None
    U = math.sqrt(40.0 * 72.0 / 300.0)  # We = rho U^2 d / sigma, micro units: 3.098 m/s
    assert t.largest_expected_speed_mps() == pytest.approx(U, rel=1e-12)
    assert t.pressure_floor_kpa() == pytest.approx(-1.0 * U * U, rel=1e-12)   # -9.6 kPa
    assert isinstance(t.eos(), TensionLimitedEOS) and t.eos().c0 == sc.eos().c0
    back = Scenario.from_toml(t.to_toml())
    assert 'pressure_floor_kpa = "auto"' in t.to_toml() and back.content_hash() == t.content_hash() != sc.content_hash()
    faster = t.with_overrides({"collision.we": 80.0})
    assert faster.pressure_floor_kpa() == pytest.approx(2 * t.pressure_floor_kpa(), rel=1e-12)
    assert t.with_overrides({"numerics.pressure_floor_kpa": -3.5}).pressure_floor_kpa() == -3.5


@pytest.mark.parametrize("change, match", [({"numerics.pressure_floor_kpa": 5.0}, "negative pressure"),
                                           ({"numerics.pressure_floor_kpa": 0}, "negative pressure"),
                                           ({"numerics.pressure_floor_kpa": "on"}, "negative pressure"),
                                           ({"numerics.pressure_floor_kpa": True}, "must be a number")])
def test_bad_pressure_floors_are_refused_naming_the_field(change, match):
    with pytest.raises(ScenarioError, match=r"numerics\.pressure_floor_kpa.*" + match):
        preset("binary").with_overrides(change)
    with pytest.raises(ScenarioError, match=r"numerics\.pressure_floor_kpa.*needs pair_style tabeos"):
        preset("coalescence").with_overrides({"numerics.pressure_floor_kpa": "auto", "numerics.pair_style": "sph/taitwater",
                                              "numerics.kernel": "lucy", "material.eos": "tait"})
