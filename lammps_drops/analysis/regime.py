"""The outcome of a collision, from the analyses of its last frame.

Criteria, applied in this order to the last analysed frame:

1. ``no contact``: no pair of drops was ever in contact (ContactSections) and none is
   pressed together at the end (below).
2. ``fragmentation``: there is at least one satellite (a fragment smaller than half
   the smallest initial drop), or more fragments than initial drops.
3. A drop *belongs* to the fragment holding most of its particles.  A pair of drops
   in one fragment is *coalesced* when both its neck radius is at least ``NECK_RATIO``
   (0.5) of the smaller drop's radius and its penetration 1 - d/(R_a + R_b) (d the
   distance of the two drops' centres of mass) at least ``PENETRATION`` (0.1): the
   liquid joins over a wide bridge and the drops have moved into one another (two
   equal drops merged into one sphere reach 0.53).  Otherwise they are
   *flocculated*: touching, flattened at the contact, each keeping its place.
   Two drops in different fragments are also *flocculated* when *pressed together*
   across a film: the gap between their bodies is below the kernel support ``film_um``
   (their particles still push on one another) and their penetration is above 0 (their
   centres are closer than R_a + R_b: they have flattened against each other).  The
   paper's model makes such a film: at 0.5 m/s its drops stop 1.0-1.25 spacings apart
   at every resolution tried, so whether the 1.1-spacing contact cutoff is crossed is
   a matter of the last hundredth of a spacing, not of the outcome.
   ``coalescence`` if any pair is coalesced, else ``flocculation`` if any pair is
   flocculated.  (Both, because at a few spacings per radius the neck of two spheres
   touching at a point already measures 0.3-0.5 R, see contact.py, and penetration
   alone cannot tell a flat contact from a merger of unequal drops.)
4. ``bouncing/separation``: drops touched at some time but at the end no two share a
   fragment or are pressed together.
"""
from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

NECK_RATIO = 0.5
PENETRATION = 0.1
REGIMES = ("no contact", "fragmentation", "coalescence", "flocculation", "bouncing/separation")


@dataclass(frozen=True)
class Outcome:
    regime: str
    reason: str
    pairs: dict = field(default_factory=dict)  # "a-b" -> "coalesced" | "flocculated" | "separate" | "never touched"


def classify(*, radii_um, final_drop_counts: np.ndarray, n_satellites: int, pairs, onset_us,
             final_neck_um, final_penetration, final_gap_um=None, film_um: float = 0.0) -> Outcome:
    """Regime from: drop radii (um); particles of each drop in each final fragment (k, n_drops);
    the number of final satellites; the pair list (a, b) with ids from 1, each pair's contact
    onset (NaN: never), final neck radius (um), final penetration and final gap between the
    drops' bodies (um; None: not known, no pair counts as pressed); ``film_um`` the largest gap
    across which two flattened drops count as pressed together (the kernel support, um)."""
    radii = np.asarray(radii_um, float)
    n_drops = len(radii)
    counts = np.asarray(final_drop_counts).reshape(-1, n_drops)
    onset = np.asarray(onset_us, float)
    pen = np.asarray(final_penetration, float)
    gap = np.full(len(pairs), np.inf) if final_gap_um is None else np.asarray(final_gap_um, float)
    pressed = (gap < film_um) & (pen > 0.0)
    home = counts.argmax(axis=0) if len(counts) else np.full(n_drops, -1)
    verdict, film = {}, []
    for k, (a, b) in enumerate(pairs):
        key = f"{a}-{b}"
        if home[a - 1] == home[b - 1] and home[a - 1] >= 0 and not np.isnan(onset[k]):
            wide = final_neck_um[k] >= NECK_RATIO * min(radii[a - 1], radii[b - 1])
            verdict[key] = "coalesced" if wide and pen[k] >= PENETRATION else "flocculated"
        elif pressed[k]:
            verdict[key] = "flocculated"
            film.append(key)
        elif np.isnan(onset[k]):
            verdict[key] = "never touched"
        else:
            verdict[key] = "separate"
    n_frag = len(counts)
    if np.all(np.isnan(onset)) and not pressed.any():
        return Outcome("no contact", "no pair of drops came within the contact cutoff", verdict)
    if n_satellites > 0 or n_frag > n_drops:
        return Outcome("fragmentation", f"{n_frag} fragments from {n_drops} drops, {n_satellites} satellite(s)",
                       verdict)
    if "coalesced" in verdict.values():
        return Outcome("coalescence", f"neck >= {NECK_RATIO} x the smaller radius and penetration >= {PENETRATION} for "
                       + ", ".join(k for k, v in verdict.items() if v == "coalesced"), verdict)
    if "flocculated" in verdict.values():
        shared = [k for k, v in verdict.items() if v == "flocculated" and k not in film]
        why = ([f"{', '.join(shared)} share a fragment, necks below {NECK_RATIO} x the smaller radius or "
                f"penetration below {PENETRATION}"] if shared else []) + \
              ([f"{', '.join(film)} pressed together across a film under {film_um:.3g} um"] if film else [])
        return Outcome("flocculation", "; ".join(why), verdict)
    return Outcome("bouncing/separation", "drops touched, then none share a fragment or are pressed together",
                   verdict)


#: the binary-collision outcomes (classify_binary)
BINARY_OUTCOMES = ("coalescence", "reflexive separation", "stretching separation", "disintegration")
#: a main drop holds at least this fraction of the smaller initial drop's mass
MAIN_DROP_FRACTION = 0.5
#: a separation is a stretching one once the smaller drop's liquid got this many mean radii past the larger's
#: along the impact (see classify_binary)
PASS_RADII = 1.0


def classify_binary(*, masses_pg, small_counts, small_drop_mass_pg: float, largest_pass_radii: float) -> Outcome:
    """The outcome of a binary collision (scenario.collision), issue 18's rule, from the fragments
    of one frame a stated time after contact and the motion of the two drops' liquids up to it:

    - *main drops*: fragments of at least MAIN_DROP_FRACTION (0.5) of the smaller initial drop's
      mass; every other fragment is a satellite (counted in the reason).
    - no main drop: ``disintegration``; one: ``coalescence``.
    - two or more: a separation, named by how far the two liquids got past each other before
      they split.  p(t) is the centre of mass of the smaller drop's particles minus that of the
      larger drop's (wherever they are) along the initial impact direction, negative at the
      start.  If its largest value over the frames up to the split (:func:`split_frame`: the
      first frame with two or more main drops after one with a single main drop; all frames
      up to the classified one where the drops never merged or never split) exceeds PASS_RADII (1) mean
      radius (R_s + R_l) / 2, the drops went past each other, as a graze does, and pulled apart:
      ``stretching separation``.  If it never did, they met as one body whose recoil split it
      (head on p stays below 0), or that turned as one body before it split: ``reflexive
      separation``.  The liquids up to the split, not the final drops: off centre a merged drop
      can turn a right angle or more before it splits, and its main drops can each hold both
      liquids (particle shifting interleaves them), so where the main drops end up does not say
      how they got there.  Not after the split either: once the labels are mixed, p is the main
      drops' separation times the difference of their shares of the smaller drop's particles,
      and it grows as they fly apart, so a longer run would name the same split otherwise (off
      centre at We 40, B 0.19: +0.12 at the split, 1.1 ms, and +0.41 by 3.7 ms, the main drops
      holding 0.55 / 0.44 of the smaller drop's particles).  A merged body keeps its liquids'
      centres within about a radius of each other (0.94 R for the two halves of a sphere of both
      drops' volume); at 16 particles across p up to the split was at most -0.20 mean radii head
      on at We 29.5, +0.12 off centre at We 40, B 0.19 (the merged drop turned about a right
      angle, then split), +0.68 at We 20, B 0.32 (turned for 1.9 ms, then split), and +2.6 and
      +4.6 at We 40, B 0.49 and 0.59 (grazes pulled apart by their ligament).

    ``masses_pg`` (k,), ``small_counts`` (k,) particles of the smaller initial drop in each
    fragment (counted in the reason); ``largest_pass_radii`` the largest p up to the split over
    the mean radius."""
    main = main_drops(masses_pg, small_drop_mass_pg)
    satellites = len(masses_pg) - len(main)
    tail = f"; {satellites} satellite(s) below {MAIN_DROP_FRACTION} x the smaller drop's mass"
    if len(main) == 0:
        return Outcome("disintegration", "no fragment holds half the smaller drop's mass" + tail)
    if len(main) == 1:
        return Outcome("coalescence", "one main drop" + tail)
    passed = float(largest_pass_radii)
    kind = "stretching separation" if passed > PASS_RADII else "reflexive separation"
    in_main = np.asarray(small_counts, float)[main]
    share = in_main / max(1.0, in_main.sum())
    more = "more" if passed > PASS_RADII else "not more"
    return Outcome(kind, f"{len(main)} main drops; the smaller drop's liquid got at most {passed:+.2f} mean radii "
                         f"past the larger's along the impact before they split ({more} than "
                         f"{PASS_RADII:g}); the main drops hold {', '.join(f'{x:.2f}' for x in share)} of the "
                         "smaller drop's particles in them" + tail)


def split_frame(main_drops_per_frame) -> int | None:
    """The frame at which a binary collision's merged drop split: the first frame with two or more
    main drops after the first frame with one; None where there is no such frame (the drops never
    merged, or never split).  ``main_drops_per_frame``: the number of main drops (:func:`main_drops`)
    in each frame."""
    n = np.asarray(main_drops_per_frame, int)
    if len(n) == 0:
        raise ValueError("main_drops_per_frame: no frames")
    merged = np.flatnonzero(n == 1)
    after = np.flatnonzero(n[merged[0]:] >= 2) if len(merged) else []
    return int(merged[0] + after[0]) if len(after) else None


def main_drops(masses_pg, small_drop_mass_pg: float) -> np.ndarray:
    """The indices of the fragments (``masses_pg``) that are main drops: MAIN_DROP_FRACTION of the
    smaller drop's mass or more."""
    return np.flatnonzero(np.asarray(masses_pg, float) >= MAIN_DROP_FRACTION * small_drop_mass_pg)


def largest_pass_um(impact_velocity_mps, relative_position_um, upto: int | None = None) -> float:
    """The largest, over the frames (up to and including frame ``upto``, all where None), of the
    two liquids' relative position (x_small - x_large, um, shape (frames, 3)) along the initial
    impact velocity ``impact_velocity_mps``: negative while the smaller drop's liquid is behind
    the larger's, positive once it has passed it."""
    u0 = np.asarray(impact_velocity_mps, float)
    speed = float(np.linalg.norm(u0))
    if not speed > 0:
        raise ValueError(f"impact_velocity_mps = {tuple(u0)}: a binary collision needs a nonzero impact velocity")
    along = np.asarray(relative_position_um, float).reshape(-1, 3) @ (u0 / speed)
    if upto is not None:
        if not 0 <= upto < len(along):
            raise ValueError(f"upto = {upto}: a frame index in [0, {len(along)})")
        along = along[:upto + 1]
    if len(along) == 0:
        raise ValueError("relative_position_um: no frames")
    return float(along.max())
