"""Figures (matplotlib, headless).  Plot functions take the analysed case,
return the figure, and save it when given a file name; nothing is computed
here that the analysis module does not already return."""
from __future__ import annotations

import math
import os

import matplotlib

if not os.environ.get("MPLBACKEND"):
    matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

UM = 1e6      # m -> µm
MM = 1e3      # m/s -> mm/s


def _spectrum_panel(ax, spectrum, peaks, f_max, colour):
    keep = spectrum.frequency <= f_max
    ax.plot(spectrum.frequency[keep], spectrum.amplitude[keep] * UM, color=colour, lw=0.8)
    top = max((p.amp for p in peaks), default=0.0) * UM
    for p in peaks:
        if p.f_hz <= f_max:
            ax.annotate(f"{p.label or '?'}\n{p.f_hz:.0f} Hz", (p.f_hz, p.amp * UM), xytext=(0, 4),
                        textcoords="offset points", ha="center", va="bottom", fontsize=6.5)
    ax.set_ylim(0, top * 1.35 if top > 0 else 1)
    ax.set_xlim(0, f_max)
    ax.set_xlabel("frequency [Hz]")


def case_figure(case, filename=None, f_max: float = 1500.0, zoom: float = 0.025, start: float = 0.25,
                station: str | None = None):
    """The paper's Figs. 3-5 layout for one case (x and y rows: time response,
    Poincaré map, spectrum), plus the orbit and a close-up of the settled motion.

    ``case`` is a ``harness.methods.paper_cases.CaseAnalysis``; ``station`` names the
    bearing station it is of, in the title."""
    fig, axes = plt.subplots(2, 4, figsize=(17, 7.6), constrained_layout=True)
    t = case.time
    settled = t >= t[0] + case.transient
    for row, (axis, signal, velocity, rev, vc, spec, peaks, colour) in enumerate((
            ("x", case.x, case.vx, case.section_rev.x, case.section_vc.x, case.spectrum_x, case.peaks_x, "C0"),
            ("y", case.y, case.vy, case.section_rev.y, case.section_vc.y, case.spectrum_y, case.peaks_y, "C3"))):
        vel_rev = case.section_rev.vx if axis == "x" else case.section_rev.vy
        vel_vc = case.section_vc.vx if axis == "x" else case.section_vc.vy
        a = axes[row, 0]
        early = t <= t[0] + start
        a.plot(t[early], signal[early] * UM, color=colour, lw=0.6)
        a.set_xlabel("time [s]")
        a.set_ylabel(f"{axis} [µm]")
        a.set_title(f"({'ae'[row]}) {axis}: time response, first {start:g} s", fontsize=9, loc="left")

        a = axes[row, 1]
        a.plot(rev * UM, vel_rev * MM, ".", ms=2.5, color=colour, label="once per revolution")
        a.plot(vc * UM, vel_vc * MM, "x", ms=4, color="k", alpha=0.6, label="once per ball passage")
        a.set_xlabel(f"{axis} [µm]")
        a.set_ylabel(f"d{axis}/dt [mm/s]")
        a.legend(fontsize=7, loc="upper right", framealpha=0.8)
        cls = case.motion_rev.motion_class
        a.set_title(f"({'bf'[row]}) Poincaré map: {cls} (revolution)", fontsize=9, loc="left")

        a = axes[row, 2]
        _spectrum_panel(a, spec, peaks, f_max, colour)
        a.set_ylabel(f"amplitude of {axis} [µm]")
        a.set_title(f"({'cg'[row]}) spectrum of {axis} (settled, Hann)", fontsize=9, loc="left")

    a = axes[0, 3]
    a.plot(case.x[settled] * UM, case.y[settled] * UM, color="0.3", lw=0.3)
    a.plot(case.section_rev.x * UM, case.section_rev.y * UM, ".", ms=2.5, color="C0", label="once per revolution")
    a.set_xlabel("x [µm]")
    a.set_ylabel("y [µm]")
    a.set_aspect("equal", adjustable="datalim")
    a.legend(fontsize=7, loc="best")
    a.set_title("(d) orbit, settled", fontsize=9, loc="left")

    a = axes[1, 3]
    window = settled & (t <= t[settled][0] + zoom)
    a.plot(t[window] * 1e3, (case.x[window] - case.x[settled].mean()) * UM, color="C0", lw=0.9, label="x - mean")
    a.plot(t[window] * 1e3, (case.y[window] - case.y[settled].mean()) * UM, color="C3", lw=0.9, label="y - mean")
    a.set_xlabel("time [ms]")
    a.set_ylabel("[µm]")
    a.legend(fontsize=7, loc="best")
    a.set_title(f"(h) settled motion, {zoom * 1e3:.0f} ms", fontsize=9, loc="left")

    fig.suptitle(f"{station + ': ' if station else ''}{case.n_balls} balls, {case.speed_rpm:.0f} rpm, unbalance {case.unbalance:g} kg.m: "
                 f"f_rot = {case.f_rot:.2f} Hz, f_vc = {case.f_vc:.2f} Hz; motion {case.motion_rev.motion_class} "
                 f"(once per revolution), {case.motion_vc.motion_class} (once per ball passage)", fontsize=10)
    if filename is not None:
        save_figure(fig, filename)
    return fig


def save_figure(fig, filename, dpi: int = 110):
    """PNG, written atomically."""
    from pathlib import Path

    from harness.files import atomic_write
    atomic_write(Path(filename), lambda f: fig.savefig(f, format="png", dpi=dpi))


def close(fig):
    plt.close(fig)


LABELS = {"speed_rpm": "speed [rpm]", "radial_clearance": "radial clearance [m]", "radial_load": "radial load [N]",
          "unbalance": "unbalance [kg.m]", "damping": "damping [N.s/m]"}


def bifurcation_figure(name, balls, branches, filename=None, section="revolution"):
    """Poincaré x (once per revolution) and peak-to-peak against the parameter,
    up-sweep and down-sweep, one row per ball count."""
    fig, axes = plt.subplots(len(balls), 2, figsize=(15, 3.3 * len(balls)), constrained_layout=True, squeeze=False)
    for row, n in enumerate(balls):
        left, right = axes[row]
        for direction, colour, marker, size in (("up", "C0", ".", 1.2), ("down", "C1", ".", 0.7)):
            rows = branches[(n, direction)]
            xs = np.concatenate([np.full(len(r[1]), r[0]) for r in rows])
            ys = np.concatenate([r[1] for r in rows]) * UM
            left.plot(xs, ys, marker, ms=size, color=colour, alpha=0.6, label=f"{direction}-sweep")
            values = [r[0] for r in rows]
            right.plot(values, [r[2] * UM for r in rows], "-", color=colour, lw=1.0, label=f"x, {direction}")
            right.plot(values, [r[3] * UM for r in rows], "--", color=colour, lw=0.8, label=f"y, {direction}")
        left.set_ylabel("Poincaré x [µm]")
        left.set_title(f"{n} balls: bifurcation diagram (once per {section.replace('-', ' ')})", fontsize=9,
                       loc="left")
        left.legend(fontsize=7, markerscale=6, loc="upper left")
        right.set_ylabel("peak-to-peak [µm]")
        right.set_yscale("log")
        right.set_title(f"{n} balls: response curve", fontsize=9, loc="left")
        right.legend(fontsize=7, ncol=2, loc="upper left")
        for a in (left, right):
            a.set_xlabel(LABELS.get(name, name))
    if filename is not None:
        save_figure(fig, filename)
    return fig


def runup_figure(frequency, speed_rpm, amplitude, n_balls, filename=None, f_max=2000.0,
                 ball_diameter=4.762e-3, inner_race_radius=9.37e-3, outer_race_radius=14.43e-3):
    """Spectrogram of x over the run-up (amplitude in dB re 1 µm) with order lines."""
    from rotorbearing.bearing.frequencies import characteristic_frequencies
    keep = frequency <= f_max
    fig, ax = plt.subplots(figsize=(11, 6.5), constrained_layout=True)
    level = 20 * np.log10(np.maximum(amplitude[keep] * UM, 1e-6))
    mesh = ax.pcolormesh(speed_rpm, frequency[keep], level, shading="nearest", cmap="magma",
                         vmin=max(level.max() - 70, -120), vmax=level.max())
    fig.colorbar(mesh, ax=ax, label="amplitude of x [dB re 1 µm]")
    rpm = np.linspace(max(speed_rpm.min(), 1.0), speed_rpm.max(), 200)
    f_rot = rpm / 60.0
    ratio = inner_race_radius / (inner_race_radius + outer_race_radius)
    bf = characteristic_frequencies(f_rot, n_balls, ball_diameter, inner_race_radius + outer_race_radius)
    lines = {"1x": f_rot, "f_vc": n_balls * ratio * f_rot, "2 f_vc": 2 * n_balls * ratio * f_rot,
             "FTF": bf.ftf, "BPFO": bf.bpfo, "BPFI": bf.bpfi, "BSF": bf.bsf}
    styles = {"1x": ("w", "-"), "f_vc": ("c", "-"), "2 f_vc": ("c", "--"), "FTF": ("y", ":"),
              "BPFO": ("lime", ":"), "BPFI": ("orange", ":"), "BSF": ("violet", ":")}
    for name, line in lines.items():
        colour, style = styles[name]
        ax.plot(rpm, line, style, color=colour, lw=1.0, label=name)
    ax.set_ylim(0, f_max)
    ax.set_xlim(speed_rpm.min(), speed_rpm.max())
    ax.set_xlabel("speed [rpm]")
    ax.set_ylabel("frequency [Hz]")
    ax.legend(loc="upper left", fontsize=8, ncol=2, framealpha=0.6)
    ax.set_title(f"Run-up, {n_balls} balls: spectrogram of x with order lines (f_vc is the paper's ball passage; "
                 f"BPFO the classical one)", fontsize=9, loc="left")
    if filename is not None:
        save_figure(fig, filename)
    return fig


def sweep_figure(rows, varied, filename=None, stations=("",)):
    """The sweep's figures against its first varied parameter, one line per
    value of the second (if any) and bearing station (``stations``: the column
    prefixes, e.g. ``bearing_a.``); ``rows`` are dicts as read from sweep.csv."""
    x_name = varied[0]
    group = varied[1] if len(varied) > 1 else None
    panels = (("p2p_x_um", "peak-to-peak x [µm]", True), ("p2p_y_um", "peak-to-peak y [µm]", True),
              ("dominant_f_hz", "dominant frequency of x [Hz]", False), ("lyapunov", "largest Lyapunov exponent [1/s]", False))
    fig, axes = plt.subplots(2, 2, figsize=(13, 8), constrained_layout=True)
    keys = sorted({r[group] for r in rows}, key=float) if group else [None]
    styles = ("-", "--", ":", "-.")
    for key in keys:
        chosen = sorted((r for r in rows if group is None or r[group] == key), key=lambda r: float(r[x_name]))
        xs = [float(r[x_name]) for r in chosen]
        for n, station in enumerate(stations):
            for ax, (column, label, log) in zip(axes.flat, panels):
                if column == "lyapunov" and n:          # the rotor's, drawn once
                    continue
                named = column if column == "lyapunov" else station + column
                ys = [float(r[named]) for r in chosen]
                words = [f"{group} = {key}" if group else "", station.rstrip(".") if column != "lyapunov" else ""]
                ax.plot(xs, ys, "." + styles[n % len(styles)], ms=3, lw=0.8,
                        label=", ".join(w for w in words if w) or None)
                chaotic = [(x, y) for x, y, r in zip(xs, ys, chosen) if r[station + "motion_class"] == "chaotic"]
                if chaotic:
                    ax.plot(*zip(*chaotic), "x", color="k", ms=5)
                ax.set_ylabel(label)
                ax.set_xlabel(LABELS.get(x_name, x_name))
                if log:
                    ax.set_yscale("log")
    if group or len(stations) > 1:
        axes[0, 0].legend(fontsize=8)
    axes[1, 1].axhline(0.0, color="0.5", lw=0.6)
    fig.suptitle("Sweep (x: classified chaotic)", fontsize=10)
    if filename is not None:
        save_figure(fig, filename)
    return fig


def drive_cycle_figure(table, profile, filename=None):
    """Speed and oil temperature, vibration level, friction power, operating clearance, the
    lubricant film (lambda and kappa) and the rating lives over a drive cycle, one panel each,
    sharing the time axis."""
    t = table["time_s"]
    after = t > 0.0
    fig, axes = plt.subplots(6, 1, figsize=(11, 13.5), sharex=True, constrained_layout=True)
    ax = axes[0]
    ax.plot(profile[:, 0], profile[:, 1], color="0.6", lw=2.5, label="profile (speed command)")
    ax.plot(t, table["speed_rpm"], color="C0", lw=1.0, label="rotor speed")
    ax.set_ylabel("speed [rpm]")
    ax.legend(loc="lower right", fontsize=8)
    twin = ax.twinx()
    twin.plot(profile[:, 0], profile[:, 2], color="C3", lw=1.0, ls="--")
    twin.set_ylabel("oil temperature [°C]", color="C3")
    ax = axes[1]
    ax.plot(t[after], table["displacement_rms_m"][after] * UM, color="C1", lw=0.9, label="displacement rms")
    ax.set_ylabel("displacement rms [µm]", color="C1")
    twin = ax.twinx()
    twin.plot(t[after], table["acceleration_rms_m_s2"][after], color="C2", lw=0.7, alpha=0.8)
    twin.set_ylabel("acceleration rms [m/s²]", color="C2")
    ax.set_title("vibration level over each communication step", fontsize=9, loc="left")
    ax = axes[2]
    ax.plot(t[after], table["power_loss_w"][after], color="C3", lw=1.0)
    ax.set_ylabel("friction power [W]")
    energy = table["energy_loss_j"][-1]
    ax.set_title(f"bearing friction (Palmgren): {energy:.0f} J over the cycle", fontsize=9, loc="left")
    ax = axes[3]
    clearance = table["operating_clearance_m"] * UM
    ax.plot(t, clearance, color="C5", lw=1.2)
    ax.axhline(0.0, color="0.4", lw=0.8, ls=":")
    ax.set_ylabel("operating clearance [µm]")
    ax.set_title(f"radial clearance at the ring temperatures (below 0: a preload); least {clearance.min():.2f} µm",
                 fontsize=9, loc="left")
    ax = axes[4]
    ax.semilogy(t[after], table["lambda_ratio_1"][after], color="C0", lw=1.0, label="λ = film / roughness")
    ax.semilogy(t[after], table["viscosity_ratio_1"][after], color="C6", lw=1.0, label="κ = ν / ν1 (ISO 281)")
    for level in (1.0, 3.0):
        ax.axhline(level, color="0.5", lw=0.6, ls=":")
    ax.set_ylabel("λ, κ")
    ax.legend(loc="upper left", fontsize=8)
    running = after & (np.abs(table["speed_rpm"]) > 0.1 * np.abs(table["speed_rpm"]).max())
    ax.set_title(f"lubricant film (Hamrock–Dowson) at the most loaded ball: least λ running "
                 f"{table['lambda_ratio_1'][running].min():.2f} (below 1 boundary, 1–3 mixed lubrication)",
                 fontsize=9, loc="left")
    ax = axes[5]
    ax.semilogy(t[after], table["l10_life_h"][after], color="C4", lw=1.0, label="L10 (basic)")
    ax.semilogy(t[after], table["l10m_life_h"][after], color="C8", lw=1.0, label="L10m (a_ISO, modified)")
    ax.set_ylabel("life so far [h]")
    ax.set_xlabel("time [s]")
    ax.legend(loc="upper right", fontsize=8)
    ax.set_title(f"ISO 281 rating lives from the history so far: L10 {table['l10_life_h'][-1]:.3g} h, L10m "
                 f"{table['l10m_life_h'][-1]:.3g} h at the end", fontsize=9, loc="left")
    for a in axes:
        a.grid(alpha=0.3)
    if filename is not None:
        save_figure(fig, filename)
    return fig


CASE_COLOURS = {9: "tab:blue", 10: "tab:orange", 11: "tab:green"}


def _index_bars(ax, names, short, groups, width=0.8):
    """Bars of total (light, with the 95 % interval) and first-order (dark, inside) indices per
    input, one bar per group; ``groups`` is [(label, colour, indices or None)]."""
    x = np.arange(len(names))
    w = width / max(len(groups), 1)
    for g, (label, colour, indices) in enumerate(groups):
        if not indices:
            continue
        pos = x - width / 2 + (g + 0.5) * w
        st = np.array([indices["ST"][n][0] for n in names])
        st_c = np.array([indices["ST"][n][1] for n in names])
        s1 = np.array([indices["S1"][n][0] for n in names])
        ax.bar(pos, st, w * 0.92, color=colour, alpha=0.35, label=f"{label}: total", edgecolor=colour)
        ax.errorbar(pos, st, yerr=st_c, fmt="none", ecolor=colour, elinewidth=0.8, capsize=1.5)
        ax.bar(pos, np.clip(s1, 0, None), w * 0.5, color=colour, label=f"{label}: first-order")
    ax.set_xticks(x, [short[n] for n in names], fontsize=7.5, rotation=30)
    tops = [indices["ST"][n][0] + indices["ST"][n][1] for _, _, indices in groups if indices for n in names]
    ax.set_ylim(0, min(1.6, max([1.0] + tops) * 1.05))     # estimates above 1 are the estimator's noise
    ax.axhline(0.1, color="0.6", lw=0.6, ls=":")
    ax.set_ylabel("Sobol index")


SHORT_FIGURE = {"mean_x_um": "mean x", "p2p_x_um": "peak-to-peak x", "p2p_y_um": "peak-to-peak y",
                "amp_fvc_x_um": "amplitude at f_vc, x", "amp_fvc_y_um": "amplitude at f_vc, y",
                "lyapunov_per_s": "Lyapunov exponent"}


def robustness_figure(doc, values, short, labels, numeric, cases, filename=None):
    """The robustness study: the distribution of each figure per case (top), the inputs'
    total and first-order Sobol indices per figure (middle) and for the paper's claims (bottom).

    ``values[n][figure]`` are the sampled figures of n balls; ``short`` maps input names to
    short labels, ``labels`` the figures to their axis labels, ``numeric`` the figures drawn,
    ``cases`` the ball counts; ``doc`` is the study's document (robustness.json)."""
    names = [i["name"] for i in doc["study"]["inputs"] if i["distribution"] != "fixed"]
    fig = plt.figure(figsize=(19, 12.5), constrained_layout=True)
    grid = fig.add_gridspec(3, len(numeric) + 1)
    study = doc["study"]
    fig.suptitle(f"How robust are the paper's figures? {study['input_sets']} input sets (SALib, N = {study['samples']}) "
                 f"around {study['speed_rpm']:g} rpm; black bar: the paper's inputs", fontsize=12)
    for col, key in enumerate(numeric + ("lyapunov_per_s",)):
        ax = fig.add_subplot(grid[0, col])
        data = [np.asarray(values[n][key], float) for n in cases]
        parts = ax.violinplot(data, positions=range(len(cases)), showextrema=False, widths=0.85)
        for body, n in zip(parts["bodies"], cases):
            body.set_facecolor(CASE_COLOURS[n])
            body.set_alpha(0.45)
        for i, (n, d) in enumerate(zip(cases, data)):
            q05, q50, q95 = np.quantile(d, [0.05, 0.5, 0.95])
            ax.vlines(i, q05, q95, color=CASE_COLOURS[n], lw=2)
            ax.plot(i, q50, "o", color="white", mec=CASE_COLOURS[n], ms=5)
            ax.plot(i, doc["cases"][str(n)]["nominal"][key], "_", color="k", ms=18, mew=2)
        ax.set_xticks(range(len(cases)), [f"{n} balls" for n in cases])
        ax.set_title(labels[key] + ("\n(motion class's proxy)" if key == "lyapunov_per_s" else ""), fontsize=9.5)
        if key.startswith(("p2p", "amp")):
            ax.set_yscale("log")
        if col == 0:
            ax.set_ylabel("distribution: 5–95 % bar, median dot")
        ax = fig.add_subplot(grid[1, col])
        groups = [(f"{n} balls", CASE_COLOURS[n], doc["cases"][str(n)]["figures"][key]["sobol"]) for n in cases]
        _index_bars(ax, names, short, groups)
        ax.set_title(f"inputs deciding the {SHORT_FIGURE[key]}", fontsize=9)
        if col == 0 and ax.get_legend_handles_labels()[0]:
            ax.legend(fontsize=6.5, ncol=1, loc="upper right")
    for j, claim in enumerate(doc["claims"]):
        ax = fig.add_subplot(grid[2, 3 * j:3 * j + 2])
        _index_bars(ax, names, short, [("claim holds", "tab:purple", claim["sobol"])], width=0.5)
        lo, hi = claim["interval_95"]
        ax.set_title(f"{claim['claim']}\nprobability {claim['probability']:.2f} (95 %: {lo:.2f}–{hi:.2f}); "
                     f"at the paper's inputs it {'holds' if claim['holds_at_paper_inputs'] else 'fails'}",
                     fontsize=9.5)
        if ax.get_legend_handles_labels()[0]:
            ax.legend(fontsize=7, loc="upper right")
        ax = fig.add_subplot(grid[2, 3 * j + 2])
        key = claim["figure"]
        diffs = [np.asarray(values[a][key], float) - np.asarray(values[b][key], float)
                 for a, b in zip(cases, cases[1:])]
        lo, hi = np.quantile(np.concatenate(diffs), [0.01, 0.99]) if len(diffs[0]) > 1 else (-1.0, 1.0)
        pad = 0.1 * (hi - lo) if hi > lo else 1e-3
        bins = np.linspace(min(lo, 0.0) - pad, max(hi, 0.0) + pad, 41)
        for (a, b), d, colour in zip(zip(cases, cases[1:]), diffs, ("tab:red", "tab:brown")):
            ax.hist(np.clip(d, bins[0], bins[-1]), bins=bins, color=colour, alpha=0.5, label=f"{a} − {b} balls")
        ax.axvline(0.0, color="k", lw=0.8)
        ax.set_xlabel(f"difference of {SHORT_FIGURE[key]} [µm]")
        ax.set_ylabel("input sets")
        ax.set_title("the claim needs both differences > 0\n(the outer 1 % piled at the edges)", fontsize=9)
        ax.legend(fontsize=7)
    if filename:
        save_figure(fig, filename)
    return fig


_LINE_COLOURS = {"FTF": "tab:green", "BPFO": "tab:red", "BPFI": "tab:blue", "BSF": "tab:purple"}


def _mark_kinematic_lines(ax, frequencies, f_rot, f_max, harmonics=3):
    """Dashed lines at the kinematic frequencies and harmonics (2 BSF for a ball), labelled once."""
    for name, base in frequencies.items():
        first = 2 if name == "BSF" else 1
        for k in range(first, harmonics + first):
            f = k * base
            if f <= f_max:
                ax.axvline(f, color=_LINE_COLOURS.get(name, "grey"), ls="--", lw=0.7, alpha=0.7,
                           label=f"{name} x{first}..{harmonics + first - 1}" if k == first else None)


def faults_figure(signals, filename=None, f_max: float = 1200.0, show: float = 0.03):
    """One row per case: the acceleration signal (a close-up of the settled run), its
    spectrum and its envelope spectrum, the kinematic fault lines marked.

    ``signals``: name -> (time, signal, harness.analysis.diagnosis.Diagnosis)."""
    fig, axes = plt.subplots(len(signals), 3, figsize=(16, 2.3 * len(signals)), constrained_layout=True,
                             squeeze=False)
    for row, (name, (t, signal, d)) in enumerate(signals.items()):
        a_time, a_spec, a_env = axes[row]
        start = t[0] + 0.5 * (t[-1] - t[0])
        keep = (t >= start) & (t <= start + show)
        a_time.plot((t[keep] - start) * MM, signal[keep], lw=0.6, color="black")
        a_time.set_ylabel(f"{name}\nax [m/s²]")
        keep = d.spectrum.frequency <= 3 * f_max
        a_spec.semilogy(d.spectrum.frequency[keep], d.spectrum.amplitude[keep], lw=0.6, color="tab:gray")
        a_spec.set_xlim(0, 3 * f_max)
        keep = d.envelope.frequency <= f_max
        a_env.plot(d.envelope.frequency[keep], d.envelope.amplitude[keep], lw=0.7, color="black")
        a_env.set_xlim(0, f_max)
        top = d.envelope.amplitude[keep & (d.envelope.frequency > 10)].max()
        a_env.set_ylim(0, 1.25 * top)
        _mark_kinematic_lines(a_env, d.frequencies, d.f_rot, f_max)
        for ax_ in (a_spec,):
            _mark_kinematic_lines(ax_, d.frequencies, d.f_rot, 3 * f_max, harmonics=1)
        a_env.text(0.99, 0.95, f"band {d.envelope.band.low / 1e3:.1f}-{d.envelope.band.high / 1e3:.1f} kHz",
                   transform=a_env.transAxes, ha="right", va="top", fontsize=7)
        if row == 0:
            a_time.set_title("signal (close-up of the settled run)")
            a_spec.set_title("spectrum [m/s²]")
            a_env.set_title("envelope spectrum [m/s²]")
            a_env.legend(fontsize=6.5, loc="upper left", ncol=2)
    axes[-1][0].set_xlabel("time [ms]")
    axes[-1][1].set_xlabel("frequency [Hz]")
    axes[-1][2].set_xlabel("frequency [Hz]")
    if filename is not None:
        save_figure(fig, filename)
    return fig


_MODE_STYLES = {"cylindrical backward": ("tab:blue", "--"), "cylindrical forward": ("tab:blue", "-"),
                "conical backward": ("tab:green", "--"), "conical forward": ("tab:green", "-")}


def campbell_figure(campbell, running_rpm, note="", filename=None):
    """The Campbell diagram: natural frequencies against speed (each mode's orbit ellipticity at the
    running speed in the legend), the 1x and varying-compliance lines (f_vc/2, f_vc, 2 f_vc), their
    crossings marked; ``campbell`` is a ``rotorbearing.analysis.rotor_modes.Campbell``."""
    rpm = campbell.speeds_rpm
    fig, ax = plt.subplots(figsize=(11, 6.5), constrained_layout=True)
    top = 1.4 * max(np.nanmax(f) for f in campbell.frequencies.values())     # room for the legend
    at_running = int(np.argmin(np.abs(rpm - running_rpm)))
    for label, freq in campbell.frequencies.items():
        colour, style = _MODE_STYLES.get(label, ("0.3", "-"))
        along_x = np.nanmean(campbell.x_fractions[label])
        moves = "along x, " if along_x > 0.9 else ("along y, " if along_x < 0.1 else "")
        ellipticity = campbell.ellipticities[label][at_running]
        ax.plot(rpm, freq, style, color=colour, lw=1.6, label=f"{label} ({moves}orbit b/a {ellipticity:.2g})")
    for name in campbell.lines:
        if name == "1x":
            colour, style = "k", "-"
        else:
            colour, style = "tab:red", "--" if name.startswith("2 ") else (":" if name.startswith("f_vc/2") else "-")
        ax.plot(rpm, campbell.line(name), style, color=colour, lw=0.9, label=name)
    for c in campbell.crossings:
        if c.frequency_hz <= top:
            ax.plot(c.speed_rpm, c.frequency_hz, "o", mfc="none", mec="k", ms=7, mew=1.1)
            near_edge = c.speed_rpm > rpm[0] + 0.92 * (rpm[-1] - rpm[0])     # label inside the axes
            ax.annotate(f"{c.speed_rpm:.0f} rpm", (c.speed_rpm, c.frequency_hz), xytext=(-5 if near_edge else 5, -11),
                        textcoords="offset points", fontsize=7, ha="right" if near_edge else "left")
    ax.axvline(running_rpm, color="0.4", lw=0.8, ls=":")
    ax.annotate(f"running speed {running_rpm:g} rpm", (running_rpm, top * 0.97), xytext=(4, 0),
                textcoords="offset points", fontsize=8, va="top", color="0.3")
    ax.set_xlim(rpm[0], rpm[-1])
    ax.set_ylim(0, top)
    ax.set_xlabel("speed [rpm]")
    ax.set_ylabel("frequency [Hz]")
    ax.legend(loc="upper left", fontsize=8, framealpha=0.9, ncol=2, title_fontsize=8,
              title=f"orbit b/a: minor over major semi-axis at {running_rpm:g} rpm (1 a circle, 0 a line)")
    ax.grid(alpha=0.25)
    ax.set_title("Campbell diagram of the rotor on two bearings" + (f": {note}" if note else "")
                 + "; circles: crossings", fontsize=9, loc="left")
    if filename is not None:
        save_figure(fig, filename)
    return fig


def two_bearing_figure(result, transient, bearings, spectra, speed_rpm, filename=None, f_max=1200.0, labels=5):
    """Each station's orbit over the settled part (the linear analysis's static point marked), and each
    bearing's force spectra along x and y with their largest lines named; ``bearings`` and ``spectra``
    as the two-bearing study computes them (per bearing: its figures, and a Spectrum of the force along
    x and along y)."""
    fig, axes = plt.subplots(3, len(bearings), figsize=(13, 12.5), constrained_layout=True,
                             gridspec_kw={"height_ratios": (1.5, 1, 1)})
    t = result["time"]
    keep = t >= t[0] + transient
    for col, (name, b) in enumerate(bearings.items()):
        ax = axes[0, col]
        x, y = result[f"{name}.x"][keep] * UM, result[f"{name}.y"][keep] * UM
        ax.plot(x, y, lw=0.3, color="tab:blue")
        ax.plot(b["static_x_um"], b["static_y_um"], "+", color="tab:red", ms=12, mew=1.5,
                label="static equilibrium (linear analysis)")
        ax.plot(x.mean(), y.mean(), "x", color="k", ms=8, label="mean of the run")
        ax.set_aspect("equal", adjustable="datalim")
        ax.set_xlabel(f"{name}.x [µm] (along the load)")
        ax.set_ylabel(f"{name}.y [µm]")
        ax.legend(fontsize=7, loc="upper left")
        ax.set_title(f"{name} at z = {b['position_m'] * 1e3:g} mm: the station's orbit, peak-to-peak x "
                     f"{b['p2p_x_um']:.3f} µm, y {b['p2p_y_um']:.3f} µm\nforce along x: lever rule "
                     f"{b['lever_rule_load_n'][0]:.3f} N, mean of the run {b['mean_force_n'][0]:.3f} N",
                     fontsize=8, loc="left")
        for row, (axis, colour) in enumerate((("x", "tab:blue"), ("y", "tab:orange")), start=1):
            ax = axes[row, col]
            s = spectra[name][axis]
            show = s.frequency <= f_max
            ax.plot(s.frequency[show], s.amplitude[show], color=colour, lw=0.8)
            shown = sorted((p for p in b[f"peaks_force_{axis}"][:labels] if p["f_hz"] <= f_max), key=lambda p: p["f_hz"])
            top = max((p["amp_n"] for p in shown), default=1.0)
            gap, last_f, last_y, highest = 0.13 * top, -math.inf, -math.inf, top
            for p in shown:
                name_of = p["label"] or (f"≈ {p['near_mode']}" if p.get("near_mode") else "?")
                at = p["amp_n"] + 0.03 * top
                if p["f_hz"] - last_f < 0.07 * f_max:        # a neighbour's label: stack above it
                    at = max(at, last_y + gap)
                last_f, last_y, highest = p["f_hz"], at, max(highest, at + gap)
                ax.annotate(f"{name_of}\n{p['f_hz']:.0f} Hz", (p["f_hz"], p["amp_n"]), xytext=(p["f_hz"], at),
                            ha="center", va="bottom", fontsize=7,
                            arrowprops={"arrowstyle": "-", "lw": 0.4, "color": "0.5"}
                            if at > p["amp_n"] + 0.05 * top else None)
            ax.set_xlim(0, f_max)
            ax.set_ylim(0, highest + 0.1 * top)
            ax.set_xlabel("frequency [Hz]")
            ax.set_ylabel(f"force {axis} amplitude [N]")
            ax.set_title(f"{name}: spectrum of the bearing force along {axis} (f_rot {b['f_rot_hz']:.1f} Hz, "
                         f"f_vc {b['f_vc_hz']:.1f} Hz)" + (f"; L10 {b['l10_h']:.3g} h" if axis == "x" else ""),
                         fontsize=8, loc="left")
    fig.suptitle(f"The rotor on two bearings at {speed_rpm:g} rpm: station orbits and bearing forces "
                 f"(settled part after {transient:g} s)", fontsize=10)
    if filename is not None:
        save_figure(fig, filename)
    return fig
