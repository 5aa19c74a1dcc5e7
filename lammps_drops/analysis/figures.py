"""Figures of a run (matplotlib, PNG), in the manner of the paper's Figs. 1-6.

- snapshots.png: the particles at several times seen along z (the collision plane is
  z = 0), coloured by drop; as the paper's Figs. 1, 3, 5.
- velocity.png: a slice |z| < one spacing through the collision plane, arrows of the
  in-plane velocity coloured by speed (m/s = mm/ms), one shared colour bar; Figs. 2, 4, 6.
- timeseries.png: contact and neck radius of each pair, fragment count, energies.

Times are given in us and in the paper's ms.
"""
from __future__ import annotations

import io

import numpy as np

from ..io import atomic_write_bytes
from ..io.dump import HEAT_TERMS

DROP_COLOURS = ("#1f77b4", "#d62728", "#2ca02c", "#9467bd", "#ff7f0e", "#8c564b")


def _plt():
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    return plt


def save_png(fig, path) -> None:
    """Write a matplotlib figure as PNG atomically (110 dpi, the project's figures' resolution)."""
    buf = io.BytesIO()
    fig.savefig(buf, format="png", dpi=110)
    atomic_write_bytes(path, buf.getvalue())


def _time_label(t_us: float) -> str:
    """'t = 0.13 us (1.3e-4 ms)': the paper quotes times in ms."""
    if t_us == 0:
        return "t = 0"
    mant, exp = f"{t_us * 1e-3:.2e}".split("e")
    return f"t = {t_us:.3g} us ({float(mant):.2g}e{int(exp)} ms)"


def _marker_area(ax, fig, spacing_um: float, x_range_um: float) -> float:
    """Marker area (pt^2) of a disk 0.9 spacing across on this axis."""
    fig.canvas.draw()
    pt_per_um = ax.get_window_extent().width / fig.dpi * 72.0 / x_range_um
    return (0.9 * spacing_um * pt_per_um) ** 2


def pick_frames(n_frames: int, count: int) -> list[int]:
    """``count`` frame indices spread evenly from the first to the last."""
    return sorted(set(np.linspace(0, n_frames - 1, min(count, n_frames)).round().astype(int).tolist()))


def _frame_data(universe, index):
    ts = universe.trajectory[index]
    return ts.time, ts.positions.astype(float), ts.velocities.astype(float), np.asarray(ts.data["mol"]).astype(int)


#: the views leave out, on each side in x and in y, what lies beyond a gap of VIEW_GAP_SPACINGS
#: spacings from the rest, at most this fraction of the particles per frame: satellites thrown far
#: off (8 of them up to 4 mm from the merged drop at We 80) do not shrink the drops into a corner,
#: while a drop, whose particles lie a spacing apart, is never cut; each panel says how many
#: particles are outside
VIEW_OUTLIER_FRACTION = 0.02
VIEW_GAP_SPACINGS = 4.0


def _trimmed(sorted_x, kmax: int, gap: float) -> tuple[float, float]:
    """The smallest and largest of ``sorted_x`` once up to ``kmax`` values at each end, lying
    beyond a gap wider than ``gap`` from the rest, are left out (the most that can be)."""
    n = len(sorted_x)
    kmax = min(kmax, (n - 1) // 2)
    d = np.diff(sorted_x)
    lo_k = max((k for k in range(1, kmax + 1) if d[k - 1] > gap), default=0)
    hi_k = max((k for k in range(1, kmax + 1) if d[n - 1 - k] > gap), default=0)
    return sorted_x[lo_k], sorted_x[n - 1 - hi_k]


def _limits(universe, frames, pad, outliers: float = VIEW_OUTLIER_FRACTION, gap_spacings: float = VIEW_GAP_SPACINGS):
    """(lo, hi) of x and y (um) over ``frames``, ``pad`` um (a spacing) beyond: in each frame and
    direction the extent of the particles less those, at most ``outliers`` N at each end, that lie
    beyond a gap of ``gap_spacings`` pads from the rest (:func:`_trimmed`)."""
    lo, hi = np.full(2, np.inf), np.full(2, -np.inf)
    for i in frames:
        x = np.sort(universe.trajectory[i].positions[:, :2], axis=0)
        k = int(outliers * len(x))
        for c in range(2):
            a, b = _trimmed(x[:, c], k, gap_spacings * pad)
            lo[c], hi[c] = min(lo[c], a), max(hi[c], b)
    return lo - pad, hi + pad


def _outside(x, lo, hi) -> int:
    """How many of the points x (N, >=2) lie outside the view [lo, hi] in x or y."""
    return int(np.count_nonzero(np.any((x[:, :2] < lo) | (x[:, :2] > hi), axis=1)))


def _view_title(t_us: float, x, lo, hi) -> str:
    n = _outside(x, lo, hi)
    return _time_label(t_us) + (f"\n({n} particle{'s' if n != 1 else ''} outside the view)" if n else "")


def snapshots(universe, path, n_drops: int, spacing_um: float, title: str, count: int = 6) -> None:
    plt = _plt()
    frames = pick_frames(universe.trajectory.n_frames, count)
    lo, hi = _limits(universe, frames, spacing_um)
    ncol = 3
    nrow = -(-len(frames) // ncol)
    fig, axes = plt.subplots(nrow, ncol, figsize=(4.2 * ncol, 4.4 * nrow), squeeze=False, constrained_layout=True)
    for ax, i in zip(axes.flat, frames):
        ax.set(xlim=(lo[0], hi[0]), ylim=(lo[1], hi[1]), aspect="equal", xlabel="x (um)", ylabel="y (um)")
    size = _marker_area(axes.flat[0], fig, spacing_um, hi[0] - lo[0])
    for ax, i in zip(axes.flat, frames):
        t, x, _, mol = _frame_data(universe, i)
        order = np.argsort(x[:, 2])  # draw from the back (low z) to the front
        colours = np.array([DROP_COLOURS[(m - 1) % len(DROP_COLOURS)] for m in mol])
        ax.scatter(x[order, 0], x[order, 1], s=size, c=colours[order], linewidths=0)
        ax.set_title(_view_title(t, x, lo, hi))
    for ax in axes.flat[len(frames):]:
        ax.set_axis_off()
    handles = [plt.Line2D([], [], ls="", marker="o", color=DROP_COLOURS[k % len(DROP_COLOURS)], label=f"drop {k + 1}")
               for k in range(n_drops)]
    fig.legend(handles=handles, loc="outside lower center", ncol=n_drops)
    fig.suptitle(f"{title}: all particles seen from +z (the nearest on top), coloured by drop")
    save_png(fig, path)
    plt.close(fig)


def velocity_fields(universe, path, spacing_um: float, title: str, count: int = 3, max_arrows: int = 800) -> None:
    plt = _plt()
    from matplotlib import colors

    frames = pick_frames(universe.trajectory.n_frames, count + 1)[1:] or [0]
    lo, hi = _limits(universe, frames, spacing_um)
    data = [_frame_data(universe, i) for i in frames]
    slabs = [(t, x[np.abs(x[:, 2]) < spacing_um], v[np.abs(x[:, 2]) < spacing_um]) for t, x, v, _ in data]
    vmax = max((np.linalg.norm(v[:, :2], axis=1).max() for _, _, v in slabs if len(v)), default=0.0)
    vmax = vmax if vmax > 0 else 1.0  # a fluid at rest: any arrow scale (all arrows have length 0)
    norm = colors.Normalize(0.0, vmax)
    fig, axes = plt.subplots(1, len(slabs), figsize=(5.0 * len(slabs) + 1, 4.6), squeeze=False, constrained_layout=True)
    q = None
    rng = np.random.default_rng(0)
    for ax, (t, x, v) in zip(axes[0], slabs):
        if len(x) > max_arrows:  # a readable field: a fixed random subset of the slice
            keep = np.sort(rng.choice(len(x), max_arrows, replace=False))
            x, v = x[keep], v[keep]
        speed = np.linalg.norm(v[:, :2], axis=1)
        q = ax.quiver(x[:, 0], x[:, 1], v[:, 0], v[:, 1], speed, cmap="viridis", norm=norm, angles="xy",
                      scale_units="xy", scale=vmax / (3.0 * spacing_um), width=0.005)
        ax.set(xlim=(lo[0], hi[0]), ylim=(lo[1], hi[1]), aspect="equal", title=_time_label(t),
               xlabel="x (um)", ylabel="y (um)")
    cb = fig.colorbar(q, ax=axes[0].tolist(), shrink=0.9)
    cb.set_label("in-plane speed (m/s = mm/ms)")
    fig.suptitle(f"{title}: velocity in the slice |z| < {spacing_um:.2g} um, at most {max_arrows} arrows "
                 f"(one 3 spacings long = {vmax:.3g} m/s)")
    save_png(fig, path)
    plt.close(fig)


def time_series(path, contact, fragments, energy, title: str, support_um: float | None = None) -> None:
    plt = _plt()
    fig, axes = plt.subplots(1, 4, figsize=(20, 4.2), constrained_layout=True)
    ax = axes[0]
    t = contact.results.time_us
    for k, (a, b) in enumerate(contact.results.pairs):
        ax.plot(t, contact.results.radius_um[:, k], "-", color=f"C{k}", label=f"contact {a}-{b}")
        ax.plot(t, contact.results.neck_radius_um[:, k], "--", color=f"C{k}", label=f"neck {a}-{b}")
    ax.set(xlabel="time (us)", ylabel="radius (um)", title="contact section (solid) and neck (dashed)")
    if len(contact.results.pairs):
        ax.legend(fontsize=8)
    else:
        ax.text(0.5, 0.5, "one drop: no pairs", transform=ax.transAxes, ha="center")
    ax = axes[1]
    sp = contact.spacing_um
    for k, (a, b) in enumerate(contact.results.pairs):
        gap = np.where(np.isfinite(contact.results.gap_um[:, k]), contact.results.gap_um[:, k], np.nan)
        ax.plot(t, gap / sp, "-", color=f"C{k}", label=f"gap {a}-{b}")
    ax.axhline(contact.cutoff_um / sp, color="k", ls=":", lw=1, label="contact cutoff")
    if support_um:
        ax.axhline(support_um / sp, color="0.5", ls="--", lw=1, label="kernel support (film limit)")
    ax.set(xlabel="time (us)", ylabel="gap (spacings)", ylim=(0, None),
           title="gap between the drops' bodies")
    if len(contact.results.pairs):
        ax.legend(fontsize=8)
    ax = axes[2]
    r = fragments.results
    ax.step(r.time_us, r.n_fragments, where="post", label=f"fragments (>= {fragments.min_particles} particles)")
    ax.step(r.time_us, r.n_satellites, where="post", label="satellites")
    ax.set(xlabel="time (us)", ylabel="count", title="fragments")
    ax.yaxis.get_major_locator().set_params(integer=True)
    ax.legend(fontsize=8)
    ax = axes[3]
    e = energy.results
    ax.plot(e.time_us, e.kinetic, label="kinetic")
    ax.plot(e.time_us, e.internal, label="internal")
    if np.any(e.pair != 0):
        ax.plot(e.time_us, e.pair, label="surface (sigma A)")
    ax.plot(e.time_us, e.total, "k--", label=f"total (drift {e.drift_rel[-1]:.1e})")
    if "pressure_heat" in e:  # run.heat_by_term: the internal energy's parts, each since the first frame
        for (term, words), marker in zip(HEAT_TERMS, ("", "^", "o", "x")):
            ax.plot(e.time_us, e[f"{term}_heat"], ":", color="C1", lw=0.8 if marker else 1.2, marker=marker,
                    ms=3, label=f"internal: {words}")
    ax.set(xlabel="time (us)", ylabel="energy (pg um$^2$/us$^2$ = 1e-15 J)", title="energy budget")
    if "pressure_heat" in e:  # eight entries: below the panel, where they hide no curve
        ax.legend(fontsize=7, ncol=2, loc="upper center", bbox_to_anchor=(0.5, -0.16))
    else:
        ax.legend(fontsize=8)
    for ax in axes:
        ax.grid(alpha=0.3)
    fig.suptitle(title)
    save_png(fig, path)
    plt.close(fig)
