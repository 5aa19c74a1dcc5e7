"""The collisions study's tiny mode runs end to end (its physics is in validation/collisions/REPORT.md)."""
from __future__ import annotations

import json
import math
from pathlib import Path

import pytest

from conftest import load_study, run_study_tiny


@pytest.mark.slow
def test_collisions_study_tiny(tmp_path):
    text, res = run_study_tiny("collisions", tmp_path)
    (t,) = res["thresholds"]
    assert t["ratio"] == 1.0 and t["ashgriz_poo_we"] == pytest.approx(18.7, abs=0.05)
    assert len(t["runs"]) == 2  # the first bracket, both ends
    for r in t["runs"]:  # each row is a run's outcome by the binary rule, or a failure that says why
        assert r["outcome"] in ("coalescence", "reflexive separation", "stretching separation", "disintegration",
                                "failed")
        assert r["oh_effective"] > r["oh_physical"] > 0
    assert "## Delta = 1, 8 particles across" in text and "Ashgriz & Poo" in text
    (o,) = res["offcentre"]  # off centre at We 40: the first bracket in B around Ashgriz & Poo's 0.391
    assert o["we"] == 40.0 and o["ashgriz_poo_b"] == pytest.approx(0.391, abs=5e-4)
    assert [r["b"] for r in o["runs"]] == pytest.approx([o["ashgriz_poo_b"] - 0.2, o["ashgriz_poo_b"] + 0.2])
    assert all(r["oh_effective"] > r["oh_physical"] > 0 for r in o["runs"])
    assert "## Off centre, Delta = 1, We = 40, 8 particles across" in text and "regime-map.png" in text
    # regenerated where the runs' folders are gone (a fresh clone): --reuse-recorded takes every row from the
    # results.json being replaced, by scenario hash, runs nothing, and keeps the outcomes and snapshots
    mod = load_study("collisions")
    fresh = tmp_path / "fresh-work"
    assert mod.main(["--tiny", "--work", str(fresh), "--out", str(tmp_path / "out"), "--reuse-recorded",
                     "--reuse-only"]) == 0
    again = json.loads((tmp_path / "out" / "results.json").read_text())
    rows = [r for t in again["thresholds"] + again["offcentre"] for r in t["runs"]]
    assert rows and all(r["recorded"] for r in rows) and not any(fresh.iterdir())
    assert [r["outcome"] for r in rows] == [r["outcome"] for t in res["thresholds"] + res["offcentre"] for r in t["runs"]]
    assert res["snapshots"] and again["snapshots"] == res["snapshots"]
    assert all((tmp_path / "out" / "figures" / name).is_file() for name in again["snapshots"])
    assert "(recorded) |" in (tmp_path / "out" / "REPORT.md").read_text()


def test_oh_water_counts_the_artificial_viscosity_and_a_too_small_oh_is_refused_before_any_run(tmp_path, capsys):
    """--oh water: each run's effective Oh is water's at its smaller drop (0.0068 at 300 um, 0.0096
    at 150 um), its name says so; an Oh the artificial viscosity alone exceeds at the top of a
    first bracket stops the study before any run, naming the option."""
    mod = load_study("collisions")
    assert mod.water_oh(1.0) == pytest.approx(1.0 / (72.0 * 300.0) ** 0.5, rel=1e-12)
    sc = mod.scenario(30.0, 0.5, 32, None, "water", 0.01)
    assert sc.ohnesorge()["effective"] == pytest.approx(mod.water_oh(0.5), rel=1e-12)
    assert sc.name.endswith("-oh0.00962-a0.01") and sc.numerics.alpha == 0.01
    assert mod.scenario(30.0, 0.5, 32).name == "headon-r0.5-we30-ppd32"   # the runs made before keep their names
    with pytest.raises(SystemExit):
        mod.main(["--ppd", "32", "--oh", "water", "--alpha", "0.02", "--work", str(tmp_path / "work"),
                  "--out", str(tmp_path / "out")])
    assert "--oh / --alpha at Delta 1, 32 across" in capsys.readouterr().err
    assert not (tmp_path / "work").exists()


def test_search_brackets_a_boundary_and_says_why_it_stopped():
    """The bisection on constructed outcomes: a boundary at B = 0.37 is bracketed within the
    first bracket's width / 2^steps; a first bracket that does not hold, or a run that stops, ends
    the search with a note naming the parameter and the point."""
    mod = load_study("collisions")

    def at_boundary(x0, stop_at=None):
        def at(x):
            failed = "Mach 0.4 at step 10" if stop_at is not None and abs(x - stop_at) < 1e-12 else None
            return {"failed": failed, "outcome": "stretching separation" if x > x0 else "coalescence"}
        return at

    above = lambda r: r["outcome"] == "stretching separation"  # noqa: E731
    mid = lambda a, b: 0.5 * (a + b)  # noqa: E731
    lo, hi, note = mod.search(at_boundary(0.37), 0.19, 0.59, 3, above, mid, "B")
    assert note is None and lo < 0.37 < hi and hi - lo == pytest.approx(0.4 / 8, rel=1e-12)
    lo, hi, note = mod.search(at_boundary(0.7), 0.19, 0.59, 3, above, mid, "B")
    assert note.startswith("the first bracket does not hold: B = 0.19 -> coalescence, B = 0.59 -> coalescence")
    lo, hi, note = mod.search(at_boundary(0.37, stop_at=0.39), 0.19, 0.59, 3, above, mid, "B")
    assert note.startswith("the run at B = 0.39 stopped: Mach 0.4") and (lo, hi) == (0.19, 0.59)  # the last that held
    # a first bracket that both ends separate moves down by half its width, once; then the bisection goes on
    seen = []

    def recording(at):
        def rec(x):
            seen.append(x)
            return at(x)
        return rec
    lo, hi, note = mod.search(recording(at_boundary(0.25)), 0.32, 0.72, 2, above, mid, "B", 1, mod.move_b)
    assert note is None and seen[:3] == pytest.approx([0.32, 0.72, 0.12]) and (lo, hi) == pytest.approx((0.22, 0.27))
    # a boundary below B_MIN: the second move reaches B_MIN, there is no room for a third, and the note says so
    lo, hi, note = mod.search(at_boundary(0.01), 0.32, 0.72, 2, above, mid, "B", 3, mod.move_b)
    assert note.startswith("the bracket does not hold (moved 2 time(s)): B = 0.05 -> stretching separation")
    assert mod.move_b(0.3, 0.8, True) == mod.B_MAX and mod.move_b(0.5, mod.B_MAX, True) is None
    # --reuse-only (at(x) None) past the first bracket: the bracket the finished runs give, no note
    found = at_boundary(0.37)
    lo, hi, note = mod.search(lambda x: found(x) if round(x, 9) in (0.19, 0.59, 0.39) else None, 0.19, 0.59, 3,
                              above, mid, "B")
    assert note is None and (lo, hi) == pytest.approx((0.19, 0.39))


def test_a_head_on_first_bracket_that_does_not_hold_moves_a_bracket_factor_past_its_end():
    """Head on, both ends of the first bracket coalescing: the search moves to hi x BRACKET_FACTOR (the
    first bracket's geometric half-width), and from the bracket found there bisects geometrically;
    with no moves it stops and says the bracket does not hold."""
    mod = load_study("collisions")
    made = []

    def fake(we, *args):
        made.append(we)
        return {"we": we, "failed": None, "separated": we > 60.0,
                "outcome": "reflexive separation" if we > 60.0 else "coalescence"}

    lo, hi = mod.first_bracket(1.0)
    t = mod.bisect(1.0, 16, 1, None, 1, True, None, run=fake, moves=1)
    assert made == pytest.approx([lo, hi, hi * mod.BRACKET_FACTOR, math.sqrt(hi * hi * mod.BRACKET_FACTOR)])
    assert t["bracket"] == pytest.approx([hi, math.sqrt(hi * hi * mod.BRACKET_FACTOR)]) and t["note"] is None
    assert mod.move_we(lo, hi, False) == pytest.approx(lo / mod.BRACKET_FACTOR)
    made.clear()
    t = mod.bisect(1.0, 16, 1, None, 1, True, None, run=fake)
    assert made == pytest.approx([lo, hi]) and t["bracket"] is None and "does not hold" in t["note"]
    # --reuse-only with the moved point not run: the note says both what the ends gave and which point is next
    t = mod.bisect(1.0, 16, 1, None, 1, True, None, run=lambda we, *a: None if we > hi else fake(we), moves=1)
    assert t["bracket"] is None and "-> coalescence" in t["note"] and f"We = {hi * 2.5:.3g}, was not run" in t["note"]


def test_offcentre_runs_are_named_by_b_and_head_on_runs_keep_their_names():
    mod = load_study("collisions")
    sc = mod.scenario(40.0, 1.0, 16, None, None, None, 0.3)
    assert sc.name == "offc-r1-we40-b0.3-ppd16" and sc.collision.b == 0.3
    assert mod.scenario(40.0, 1.0, 16).name == "headon-r1-we40-ppd16"
    assert mod.first_bracket_b(1.0, 20.0) == pytest.approx((0.5203 - 0.2, 0.5203 + 0.2), abs=1e-4)
    assert mod.first_bracket_b(1.0, 1e4)[0] == mod.B_MIN   # kept within [B_MIN, B_MAX]


def test_a_longer_offcentre_run_is_the_presets_run_continued_and_the_report_sets_them_side_by_side():
    """Run to 6 capillary times, a point keeps the preset's dump and thermo intervals (up to three
    capillary times it is the preset's run, which it can extend) and a name of its own; a shorter
    run dumps as any run.  The report sets each point's outcomes at both lengths side by side and
    the map takes the longest."""
    from lammps_drops.engine.extend import check_extension

    mod = load_study("collisions")
    base = mod.scenario(40.0, 1.0, 16, None, "water", 0.005, 0.3)
    longer = mod.scenario(40.0, 1.0, 16, 6.0, "water", 0.005, 0.3)
    assert longer.name == base.name + "-t6" and longer.run.end_time_us == pytest.approx(2 * base.run.end_time_us)
    assert longer.steps()["dump"] == base.steps()["dump"] and longer.steps()["total"] > base.steps()["total"]
    check_extension({"scenario_hash": base.content_hash()}, base, longer)    # refuses what it cannot continue
    short = mod.scenario(40.0, 1.0, 16, 1.5, "water", 0.005, 0.3)
    assert short.run.dump_interval_us == pytest.approx(short.run.end_time_us / 20)

    def run(b, outcome, passed):
        return {"b": b, "outcome": outcome, "largest_pass_radii": passed}

    def t(times, runs, bracket):
        return {"we": 40.0, "ppd": 16.0, "capillary_times": times, "runs": runs, "bracket": bracket, "note": None}

    res = {"offcentre": [t(3.0, [run(0.39, "coalescence", 1.27), run(0.44, "stretching separation", 1.76)], [0.39, 0.44]),
                         t(6.0, [run(0.39, "stretching separation", 2.5), run(0.34, "coalescence", 0.8)], [0.34, 0.39])]}
    assert [x["capillary_times"] for x in mod._final_offcentre(res)] == [6.0]
    text = "\n".join(mod._by_duration(res))
    assert "| 40 | 16 | 0.39 | coalescence (1.27) | stretching separation (2.5) |" in text
    assert "0.34 |" not in text and "0.44 |" not in text     # points run at one length only: in their own tables
    assert "3: B 0.39-0.44; 6: B 0.34-0.39" in text
    assert mod._by_duration({"offcentre": res["offcentre"][:1]}) == []    # one length: nothing to set side by side
    assert mod._final_offcentre({"offcentre": [{"we": 20.0}]}) == [{"we": 20.0}]    # recorded before the option


def test_a_continued_runs_wall_time_counts_the_run_it_continued(tmp_path):
    mod = load_study("collisions")
    assert mod._wall_s({"lammps_wall_s": 700.0}) == 700.0
    assert mod._wall_s({"lammps_wall_s": 700.0, "extended_from": {"lammps_wall_s": 900.0}}) == 1600.0
    (tmp_path / "manifest.json").write_text(json.dumps({"lammps_wall_s": 800.0}))    # recorded before it was kept
    assert mod._wall_s({"lammps_wall_s": 700.0, "extended_from": {"folder": str(tmp_path)}}) == 1500.0
    assert mod._wall_s({"lammps_wall_s": 700.0, "extended_from": {"folder": str(tmp_path / "gone")}}) is None
    # a resumed run's manifest times its last segment only: the column says so
    assert mod._wall_note({"wall_segments": 4}) == " (the last of 4 segments)"
    assert mod._wall_note({"wall_segments": 1, "recorded": True}) == " (recorded)"
    assert mod._wall_note({}) == ""    # a row recorded before the count was kept


def test_a_recorded_run_is_taken_by_its_hash_and_nothing_else_is(tmp_path):
    """--reuse-recorded: a point with no finished folder is the earlier results.json's row whose scenario
    hash is this code's for that point (marked recorded, nothing run or written); a row of another
    scenario (here another alpha, so another hash) is not taken for it, and a file that is not a
    results.json is refused naming the option."""
    mod = load_study("collisions")
    sc = mod.scenario(40.0, 1.0, 16, None, "water", 0.005, 0.3)
    row = {"we": 40.0, "b": 0.3, "outcome": "coalescence", "commit": "abc1234", "hash": sc.content_hash()}
    other = dict(row, hash=mod.scenario(40.0, 1.0, 16, None, "water", 0.004, 0.3).content_hash())
    results = tmp_path / "results.json"
    results.write_text(json.dumps({"thresholds": [], "offcentre": [{"runs": [row, other]}],
                                   "checks": [{"ends": [{"fine": None}]}]}))
    record = mod.read_record(results)
    assert set(record) == {row["hash"], other["hash"]}
    work = tmp_path / "work"
    got = mod.one_run(40.0, 1.0, 16, work, 1, True, None, "water", 0.005, 0.3, recorded=record)
    assert got == dict(row, recorded=True) and not work.exists()
    assert mod.one_run(40.0, 1.0, 16, work, 1, True, None, "water", 0.005, 0.3,
                       recorded={other["hash"]: other}) is None     # --reuse-only: not run
    assert mod.one_run(40.0, 1.0, 16, work, 1, True, None, "water", 0.004, 0.3, recorded=record) == dict(
        other, recorded=True)                                                   # each point its own row
    assert mod.one_run(40.0, 1.0, 16, work, 1, True, None, "water", 0.003, 0.3, recorded=record) is None
    (tmp_path / "bad.json").write_text("{}")
    with pytest.raises(mod.ScenarioError, match="--reuse-recorded"):
        mod.read_record(tmp_path / "bad.json")
    assert "; 1 of the 2 runs are the earlier results.json's record" in mod._recorded_words([got, {"recorded": False}])
    assert mod._recorded_words([{"recorded": False}]) == ""


def test_off_centre_brackets_are_checked_at_each_length_with_that_lengths_runs(tmp_path):
    """resolution_checks: an off-centre boundary bisected at 3 and at 6 capillary times is checked
    at the finer resolution at both lengths (the 3-time runs first, with the preset's end, None;
    the 6-time ones with 6), each check records its length, and the report's section says it; a
    head-on bracket's runs take the head-on end; a bracket at the check's own resolution is not
    checked."""
    mod = load_study("collisions")

    def bracket(times, ppd=16.0):
        return {"ratio": 1.0, "we": 20.0, "ppd": ppd, "bracket": [0.37, 0.42], "threshold_b": 0.395,
                "ashgriz_poo_b": 0.52, "capillary_times": times,
                "runs": [{"b": 0.37, "outcome": "coalescence"}, {"b": 0.42, "outcome": "stretching separation"}]}
    head = {"ratio": 1.0, "ppd": 16.0, "bracket": [23.5, 29.5], "ashgriz_poo_we": 18.7,
            "runs": [{"we": 23.5, "outcome": "coalescence"}, {"we": 29.5, "outcome": "reflexive separation"}]}
    res = {"thresholds": [head], "offcentre": [bracket(6.0), bracket(3.0), bracket(3.0, ppd=32.0)]}
    ends = []

    def run(we, ratio, ppd, work, ranks, reuse_only, end, oh, alpha, b=0.0):
        ends.append((b, end))
        return None    # not run: every verdict 'not all run'

    checks = mod.resolution_checks(res, [32.0], tmp_path, 1, True, None, {3.0: None, 6.0: 6.0}, run=run)
    assert [c.get("capillary_times") for c in checks] == [None, 3.0, 6.0]
    assert ends == [(0.0, None), (0.0, None), (0.37, None), (0.42, None), (0.37, 6.0), (0.42, 6.0)]
    text = mod.report({"args": "", "commit": "abc1234", "date": "2026-12-25", "wall_s": 1.0, "thresholds": [],
                       "offcentre": [], "checks": checks[1:]})
    assert "16-across bracket, 32 across, to 3 capillary times" in text
    assert "16-across bracket, 32 across, to 6 capillary times" in text


def test_a_head_on_bracket_says_how_well_it_knows_the_threshold():
    """A head-on bracket's report line gives its geometric half-width, and where only the first
    bracket (centred on Ashgriz & Poo's threshold by construction) was run, that its middle is no
    measurement of the distance to theirs; a bisected bracket drops that caveat."""
    mod = load_study("collisions")

    def row(we, outcome):
        return {"we": we, "b": 0.0, "u_rel_mps": 1.0, "outcome": outcome, "failed": None, "fragments": 1,
                "satellites": 0, "mach_max": 0.1, "oh_physical": 0.007, "oh_effective": 0.0096, "particles": 100,
                "wall_s": 1.0, "commit": "abc1234", "heat_frac": None}

    lo, hi = mod.first_bracket(0.5)
    t = {"ratio": 0.5, "ppd": 16.0, "ashgriz_poo_we": mod.ashgriz_poo_reflexive_we(0.5), "bracket": [lo, hi],
         "runs": [row(lo, "coalescence"), row(hi, "reflexive separation")], "note": None}
    res = {"args": "", "commit": "abc1234", "date": "2026-12-21", "wall_s": 60.0, "thresholds": [t],
           "offcentre": [], "checks": []}
    text = mod.report(res)
    assert f"known to a factor {mod.BRACKET_FACTOR:.2f} either way" in text
    assert "so its middle says only that the threshold lies within it" in text
    mid = math.sqrt(lo * hi)
    t.update(bracket=[lo, mid], runs=t["runs"] + [row(mid, "reflexive separation")])
    text = mod.report(res)
    assert f"known to a factor {math.sqrt(mid / lo):.2f} either way" in text and "says only that" not in text


def test_heat_budget_reads_the_heat_at_the_first_real_dip_of_the_kinetic_energy(tmp_path):
    """On a constructed thermo.csv: a small wobble at the start (KE above KE_DIP of its largest) is
    not the widest deformation; the first minimum below it is, and the heat there is IE over
    KE0 + sigma A0 (1 - the merged sphere's area over the drops'), 1 - 2^(-1/3) for equal drops;
    Lamb's yardstick follows 1 - exp(-10 nu t / R^2).  A kinetic energy that never dips gives None."""
    mod = load_study("collisions")
    from lammps_drops.io import write_thermo_csv

    ke = [10.0, 9.5, 9.7, 6.0, 3.0, 2.0, 2.5, 4.0]   # 9.5 is a wobble (above 0.8 x 10), 2.0 the dip
    ie = [0.0, 0.1, 0.2, 1.0, 2.0, 3.0, 3.5, 4.0]
    rows = [{"Step": i, "Time": 10.0 * i, "KinEng": k, "c_ie": e, "PotEng": 20.0, "v_etot": 0.0,
             "c_rhomin": 1.0, "c_rhomax": 1.0} for i, (k, e) in enumerate(zip(ke, ie))]
    write_thermo_csv(tmp_path / "thermo.csv", rows)
    summary = {"collision": {"diameter_large_um": 300.0, "ratio": 1.0}, "viscosity_mpas": {"effective": 1.0}}
    h = mod.heat_budget(tmp_path, summary)
    available = 10.0 + 20.0 * (1.0 - 2.0 ** (-1.0 / 3.0))
    assert h["t_widest_us"] == 50.0 and h["heat_frac"] == pytest.approx(3.0 / available, rel=1e-12)
    r_merged = 150.0 * 2.0 ** (1.0 / 3.0)
    assert h["lamb_frac"] == pytest.approx(1.0 - math.exp(-10.0 * 1.0 * 50.0 / r_merged**2), rel=1e-12)
    write_thermo_csv(tmp_path / "thermo.csv", [dict(r, KinEng=10.0 + i) for i, r in enumerate(rows)])
    assert mod.heat_budget(tmp_path, summary)["heat_frac"] is None


def test_resolution_check_reruns_a_brackets_ends_and_says_where_the_threshold_went(tmp_path):
    """The check on constructed outcomes: a 16-across bracket [0.19, 0.29] in B rerun at 24 across
    where the boundary has moved to 0.33 says 'above' (both ends coalesce), at 0.24 'within',
    at 0.1 'below'; an end that stopped or was not run leaves it unknown unless the other end alone
    says where it went (an upper end that no longer separates); an end that changed sides walks
    on in steps of the coarse bracket's width to a bracket at the finer resolution; head on, the ends are
    Weber numbers and the test is any separation."""
    mod = load_study("collisions")
    t = {"ratio": 1.0, "we": 40.0, "ppd": 16.0, "bracket": [0.19, 0.29], "threshold_b": 0.24, "ashgriz_poo_b": 0.39,
         "runs": [{"b": 0.19, "outcome": "coalescence"}, {"b": 0.29, "outcome": "stretching separation"}]}
    calls = []

    def fake(boundary, failed_at=None):
        def run(we, ratio, ppd, work, ranks, reuse_only, end, oh, alpha, b=0.0):
            calls.append((we, ppd, b))
            x = b if b else we
            if failed_at is not None and x == failed_at:
                return {"failed": "Mach 0.31", "outcome": "failed", "separated": None}
            sep = x > boundary
            out = ("stretching separation" if b else "reflexive separation") if sep else "coalescence"
            return {"failed": None, "outcome": out, "separated": sep}
        return run

    args = (24.0, tmp_path, 1, True, None, "water", 0.005)
    for boundary, verdict in ((0.33, "above"), (0.24, "within"), (0.1, "below")):
        c = mod.check_resolution(t, *args, run=fake(boundary))
        assert c["verdict"] == verdict and c["ppd"] == 24.0 and c["coarse_ppd"] == 16.0
    assert calls[:2] == [(40.0, 24.0, 0.19), (40.0, 24.0, 0.29)]
    # boundary 0.1: both ends separate, so the check stepped down to 0.09 (no coarse run there)
    assert c["fine_bracket"] == pytest.approx([0.09, 0.19])
    assert [(e["coarse"] or {}).get("outcome") for e in c["ends"]] == [None, "coalescence", "stretching separation"]
    assert mod.check_resolution(t, *args, run=fake(0.24, failed_at=0.29))["verdict"] == "lower end only, still does not"
    assert mod.check_resolution(t, *args, run=lambda *a, **k: None)["verdict"] == "not all run"
    assert mod.resolution_verdict(True, False) == "inverted"
    assert mod.resolution_verdict(None, False) == "above, upper end only"   # one end alone, where it says something
    assert mod.resolution_verdict(True, None) == "below, lower end only"
    assert mod.resolution_verdict(None, True) == "upper end only, still separates"   # says less, but something
    assert mod.resolution_verdict(False, None) == "lower end only, still does not"
    assert mod.resolution_verdict(None, None) == "not all run"
    assert mod.check_resolution(dict(t, bracket=None), *args, run=fake(0.24)) is None
    # where an end changed sides, steps of the coarse bracket's width (0.1) beyond it until one is
    # across, taking a coarse run's parameter where a step lands on it (0.39: reused, so not rerun
    # at 16 across) and stopping at MAX_WALK steps or at B_MIN
    walk = dict(t, runs=t["runs"] + [{"b": 0.39, "outcome": "stretching separation"},
                                     {"b": 0.59, "outcome": "stretching separation"}])
    calls.clear()
    c = mod.check_resolution(walk, *args, run=fake(0.45))
    assert c["verdict"] == "above" and c["fine_bracket"] == [0.39, pytest.approx(0.49)] and c["ashgriz_poo"] == 0.39
    assert [b for _, _, b in calls] == pytest.approx([0.19, 0.29, 0.39, 0.49])
    assert [b for _, _, b in calls][2] == 0.39                                  # the coarse point itself
    assert [e["x"] for e in c["ends"]] == pytest.approx([0.19, 0.29, 0.39, 0.49])
    assert mod.check_resolution(walk, *args, run=fake(0.33))["fine_bracket"] == [0.29, 0.39]
    assert mod.check_resolution(walk, *args, run=fake(0.24))["fine_bracket"] == [0.19, 0.29]
    calls.clear()
    c = mod.check_resolution(walk, *args, run=fake(0.75))
    assert c["fine_bracket"] is None and c["walk_stop"] == "limit" and c["walk"] == "up"   # past MAX_WALK steps
    assert len(calls) == 2 + mod.MAX_WALK
    assert mod.check_resolution(walk, *args, run=fake(0.45))["walk_stop"] is None       # bracketed

    def missing_above(boundary):   # the walk's second step not run yet (--reuse-only)
        inner = fake(boundary)
        return lambda *a, **k: None if a[-1] > 0.4 else inner(*a, **k)
    c = mod.check_resolution(walk, *args, run=missing_above(0.45))
    assert c["fine_bracket"] is None and c["walk_stop"] == "not run" and c["ends"][-1]["x"] == pytest.approx(0.49)
    assert mod.check_resolution(walk, *args, run=fake(0.07))["fine_bracket"] == pytest.approx([0.05, 0.09])  # to B_MIN
    c = mod.check_resolution(walk, *args, run=fake(0.01))
    assert c["fine_bracket"] is None and c["walk_stop"] == "bound" and c["walk"] == "down"   # nothing below B_MIN
    step = mod.walk_step(0.2, 0.3, True, {0.8})
    assert step(0.85, +1) == mod.B_MAX and step(mod.B_MAX, +1) is None and step(0.7 + 1e-12, +1) == 0.8

    def inverted(we, ratio, ppd, work, ranks, reuse_only, end, oh, alpha, b=0.0):
        sep = b in (0.19, 0.59)   # no one boundary: the lower end separates, the upper does not
        return {"failed": None, "outcome": "stretching separation" if sep else "coalescence", "separated": sep}
    c = mod.check_resolution(walk, *args, run=inverted)
    assert c["verdict"] == "inverted" and c["fine_bracket"] is None and len(c["ends"]) == 2   # and no walk
    head = {"ratio": 1.0, "ppd": 16.0, "bracket": [18.7, 29.6], "threshold_we": 23.5, "ashgriz_poo_we": 18.7,
            "runs": [{"we": 18.7, "outcome": "coalescence"}, {"we": 29.6, "outcome": "reflexive separation"}]}
    c = mod.check_resolution(head, *args, run=fake(35.0))
    assert c["verdict"] == "above" and c["fine_bracket"] == pytest.approx([29.6, 29.6 ** 2 / 18.7])   # geometric
    # every verdict the rule can give has the report's words
    states = (True, False, None)
    assert {mod.resolution_verdict(a, b) for a in states for b in states} == set(mod.VERDICT_WORDS)


def test_a_section_with_no_run_gets_one_line_and_no_empty_table():
    """Under --reuse-only a length or size ratio may have no finished run: the report says so in
    one line instead of printing a table head with no rows."""
    mod = load_study("collisions")
    res = json.loads((Path(__file__).resolve().parents[1] / "validation" / "collisions" / "results.json").read_text())
    empty_t = dict(res["thresholds"][0], runs=[], bracket=None, note="not run (--reuse-only)")
    empty_o = dict(res["offcentre"][0], runs=[], bracket=None, note="not run (--reuse-only)")
    res["thresholds"], res["offcentre"] = [empty_t], [empty_o]
    text = mod.report(res)
    assert "- Not run: --reuse-only found no finished run of it." in text
    assert f"- Not run to {mod._times(empty_o):g} capillary times: --reuse-only found" in text
    assert "| We | U (m/s) |" not in text and "| B | outcome |" not in text


def test_smooth_normals_runs_are_their_own_runs_and_their_report_says_so():
    """--smooth-normals: the runs carry numerics.tension_smooth_normals, their names end in -sn and
    their hashes differ, so they never reuse (or are reused as) the preset's runs; the preset's
    names and hashes stay; the report's header names the option, and a report written elsewhere
    points to the study's record of what was tried instead of repeating it."""
    mod = load_study("collisions")
    raw = mod.scenario(37.1, 1.0, 32, None, "water", 0.005)
    smooth = mod.scenario(37.1, 1.0, 32, None, "water", 0.005, 0.0, True)
    assert raw.name == "headon-r1-we37.1-ppd32-oh0.0068-a0.005" and not raw.numerics.tension_smooth_normals
    assert smooth.name == raw.name + "-sn" and smooth.numerics.tension_smooth_normals
    assert smooth.content_hash() != raw.content_hash()
    assert mod.scenario(40.0, 1.0, 16, 6.0, None, None, 0.3, True).name == "offc-r1-we40-b0.3-ppd16-sn-t6"
    res = {"args": "--smooth-normals", "commit": "abc1234", "date": "2026-12-24", "wall_s": 0.0, "ppds": [16.0],
           "thresholds": [], "offcentre": [], "checks": [], "oh": "water", "alpha": 0.005}
    plain = mod.report(res)
    assert "tension_smooth_normals" not in plain.split("## ")[0] and mod.TRIED[0] in plain
    marked = mod.report(dict(res, smooth_normals=True, history=False))
    assert "numerics.tension_smooth_normals (--smooth-normals" in marked.split("## ")[0]
    assert mod.TRIED[0] not in marked and "validation/collisions/REPORT.md (What was tried)" in marked


def test_shift_sheet_runs_are_their_own_runs_and_their_report_says_so():
    """--shift-sheet-normal: the runs carry numerics.shift_sheet_normal, their names end in -ss (after
    -sn where both are set) and their hashes differ; the header names the option, with or without
    smoothed normals."""
    mod = load_study("collisions")
    smooth = mod.scenario(29.5, 1.0, 32, None, "water", 0.005, 0.0, True)
    both = mod.scenario(29.5, 1.0, 32, None, "water", 0.005, 0.0, True, True)
    assert both.name == smooth.name + "-ss" and both.numerics.shift_sheet_normal
    assert not smooth.numerics.shift_sheet_normal and both.content_hash() != smooth.content_hash()
    res = {"args": "", "commit": "abc1234", "date": "2026-12-25", "wall_s": 0.0, "ppds": [16.0],
           "thresholds": [], "offcentre": [], "checks": [], "oh": "water", "alpha": 0.005, "history": False}
    assert "shift_sheet_normal" not in mod.report(res).split("## ")[0]
    for smooth_normals in (False, True):
        head = mod.report(dict(res, smooth_normals=smooth_normals, shift_sheet=True)).split("## ")[0]
        assert "numerics.shift_sheet_normal (--shift-sheet-normal" in head


def _rows_keeping_their_hash(mod, res: dict, equal_only: bool) -> int:
    """Assert that every table row of a study's results.json ``res`` (with ``equal_only``, its Delta 1
    rows) has the scenario hash this code gives its point with the study's settings; return how many."""
    rows = 0
    for t in res["thresholds"] + res["offcentre"]:
        times = mod._times(t)
        end = None if times == mod.BINARY_CAPILLARY_TIMES else times
        for r in t["runs"]:
            if equal_only and r["ratio"] != 1.0:
                continue
            sc = mod.scenario(r["we"], r["ratio"], r["ppd"], end, res["oh"], res["alpha"], r["b"],
                              res.get("smooth_normals", False))
            assert sc.content_hash() == r["hash"], sc.name
            rows += 1
    return rows


@pytest.mark.parametrize("folder, oh, alpha", [
    ("smooth-normals", "water", 0.005),   # the head-on Delta 1 bisection at 16 across, 2026-12-24
    ("oh0.003", 0.003, 0.0025),           # the same at Ashgriz & Poo's Oh, 2026-12-24 (an eighth session)
])
def test_every_recorded_smooth_normals_row_keeps_its_scenario_hash(folder, oh, alpha):
    """The same for the studies made again with --smooth-normals (validation/collisions/<folder>):
    each results.json says so and names its viscosity, and each row's hash is the one this code
    gives that point with them."""
    mod = load_study("collisions")
    res = json.loads((Path(__file__).resolve().parents[1] / "validation" / "collisions" / folder
                      / "results.json").read_text())
    assert res["smooth_normals"] is True
    assert (res["oh"], res["alpha"]) == (oh, alpha)
    assert _rows_keeping_their_hash(mod, res, equal_only=False) >= 5    # the five points of a bisection


def test_every_recorded_equal_drop_row_keeps_its_scenario_hash():
    """The recorded rows are reused by scenario hash (--reuse-recorded): a change to the preset or to
    the study's scenario() that altered an equal-drop run's scenario would silently drop its row.
    Each Delta 1 row of results.json must be the hash this code gives its point."""
    mod = load_study("collisions")
    res = json.loads((Path(__file__).resolve().parents[1] / "validation" / "collisions" / "results.json").read_text())
    rows = _rows_keeping_their_hash(mod, res, equal_only=True)
    assert rows >= 20    # the report's Delta 1 tables: 5 head on and 25 off centre on 2026-12-22
    # the resolution checks' runs are recorded the same way (read_record): head on at the preset's end,
    # off centre at the check's own length (as main() passes them)
    for c in res.get("checks", []):
        times = mod._times(c)
        end = (None if times == mod.BINARY_CAPILLARY_TIMES else times) if c["offcentre"] else None
        for e in c["ends"]:
            r = e["fine"]
            if r is None or r["ratio"] != 1.0:
                continue
            sc = mod.scenario(r["we"], r["ratio"], r["ppd"], end, res["oh"], res["alpha"], r["b"],
                              res.get("smooth_normals", False))
            assert sc.content_hash() == r["hash"], sc.name
            rows += 1
    assert rows >= 33    # and the 32-across checks at We 23.5 and 29.5 on 2026-12-22, 37.1 on 2026-12-24


def test_figure_titles_tell_studies_of_other_viscosity_or_curvature_apart():
    """The head-on figures of the smoothed study at water's Oh and at Oh 0.003 were byte-identical (the
    same outcomes at the same We): their titles now carry the runs' setting."""
    mod = load_study("collisions")
    words = {mod._figure_setting(r) for r in ({"oh": "water", "smooth_normals": True}, {"oh": 0.003, "smooth_normals": True},
                                              {"oh": "water"}, {"oh": None})}
    assert words == {"effective Oh water's own, smoothed normals", "effective Oh 0.003, smoothed normals",
                     "effective Oh water's own", "water's viscosity"}
