"""What every FMU carries for a user browsing a library: documentation/index.html and an icon.

Both come from the tables the modelDescription is written from (the slave's
variables, the declared ranges, the model's metadata) and from the model
notes below, so the page cannot disagree with the interface it documents.
The icon is drawn here, pixel by pixel, so that a build is reproducible
byte for byte and needs no plotting library.

Where the standards put them:
- FMI 2.0: ``documentation/index.html`` and ``model.png`` at the archive's root;
- FMI 3.0: ``documentation/index.html`` and ``terminalsAndIcons/icon.png``.
"""
from __future__ import annotations

import html
import math
import struct
import zlib

import numpy as np

from .model_description import causality_of

#: the model notes: what it is, its equations in brief, its sources and its limits
NOTES = {
    "RotorBearing": {
        "summary": "A rigid rotor on one deep-groove ball bearing (NSK 6002 by default), two degrees of "
                   "freedom (x along the radial load, y across it), integrated by fixed-step RK4 inside each doStep. "
                   "The balls orbit with the cage, so the bearing's stiffness varies at the ball-pass "
                   "(varying-compliance) frequency; with the radial internal clearance and the Hertzian "
                   "contact this makes the response nonlinear.",
        "equations": [
            "m x'' + c x' + Σ_j K (x cos θ_j + y sin θ_j − γ)_+^1.5 cos θ_j = W + F_x(t)",
            "m y'' + c y' + Σ_j K (x cos θ_j + y sin θ_j − γ)_+^1.5 sin θ_j = F_y(t)",
            "θ_j = ω_cage t + 2π (j − 1) / N,   ω_cage = ω r_inner / (r_inner + r_outer)",
            "F_x, F_y: the inputs F_ext_x, F_ext_y (fixed in space) plus F_rot (fixed in the rotor), "
            "and the unbalance force unbalance·ω² along the rotor angle; W: the constant radial load, along +x",
            "K: Hertzian contact stiffness of a ball on both races; γ: the radial clearance "
            "(radial_clearance at reference_temperature, changed by the rings' thermal expansion at "
            "their operating temperatures; a negative γ is a preload)",
            "interval outputs (over each communication step): vibration levels, contact pressure, "
            "friction torque (Palmgren), basic and modified rating life (ISO 281, a_ISO with the "
            "lubricant's viscosity ratio κ from ASTM D341 and Hamrock–Dowson film thickness)",
        ],
        "sources": [
            "Dynamic analysis of rotor–ball bearing system of air conditioning motor of electric vehicle "
            "(the model's equations 8–11 and its study case: NSK 6002, 5500 rpm, 9–11 balls)",
            "ISO 281:2007 (dynamic load rating, life, a_ISO), ISO 76:2006 (static load rating)",
            "ASTM D341-09 (viscosity against temperature); Hamrock and Dowson (1977), minimum film thickness",
            "Harris and Kotzalas, Rolling Bearing Analysis (Hertz contact, kinematics)",
        ],
        "limits": [
            "Radial plane only: no axial load, no tilt of the rotor, no contact angle change.",
            "Rigid rotor and housing; the bearing's own damping is a viscous coefficient.",
            "No ball–cage or ball–race slip; the cage turns at its kinematic speed.",
            "Ring fits (interference on shaft and housing) are not modelled in the clearance.",
            "Each doStep holds the inputs constant over the step (omega changes linearly with alpha).",
            "A communication step of more than max_solver_steps_per_step solver steps is refused.",
        ],
    },
    "TwoBearingRotor": {
        "summary": "A rigid rotor on two deep-groove ball bearings (NSK 6002 by default) at the axial stations "
                   "bearing_a_position and bearing_b_position, four degrees of freedom: the centre of mass x, y and "
                   "the tilts about x and y, with the gyroscopic coupling of the polar inertia at speed. Each "
                   "bearing is RotorBearing's (Hertzian contact, clearance, varying compliance with its own cage, "
                   "faults, operating envelope) with its own parameters, prefixed bearing_a. and bearing_b.",
        "equations": [
            "station s at axial position z_s: x_s = x + z_s θ_y,  y_s = y − z_s θ_x",
            "m x'' = W + F_x(t) − Σ_s [c_s x_s' + Σ_j K_s (x_s cos θ_sj + y_s sin θ_sj − γ_s)_+^1.5 cos θ_sj]",
            "m y'' = F_y(t) − Σ_s [c_s y_s' + Σ_j K_s (x_s cos θ_sj + y_s sin θ_sj − γ_s)_+^1.5 sin θ_sj]",
            "I_t θ_x'' = M_x − I_p ω θ_y',   I_t θ_y'' = M_y + I_p ω θ_x'",
            "M_y = Σ z f_x,  M_x = −Σ z f_y over the forces f at their stations (bearings, load at "
            "load_position, static unbalance and F_rot at unbalance_position), plus the couple unbalance's "
            "moment couple_unbalance·ω² and M_rot, turning with the rotor",
            "interval outputs per bearing (over each communication step), as RotorBearing's; "
            "friction_torque, power_loss, energy_loss: the two bearings' sums",
        ],
        "sources": [
            "Dynamic analysis of rotor–ball bearing system of air conditioning motor of electric vehicle "
            "(each bearing: its equations 8–11)",
            "Genta, Dynamics of Rotating Systems (rigid rotor on two supports, gyroscopic moments)",
            "ISO 281:2007, ISO 76:2006, ASTM D341-09, Hamrock and Dowson (1977), as RotorBearing",
        ],
        "limits": [
            "Rigid rotor: no shaft bending; small tilts (linear kinematics of the stations).",
            "Each bearing carries radial load only: no axial load, no moment stiffness of a single bearing.",
            "No ball–cage or ball–race slip; each cage turns at its kinematic speed.",
            "Each doStep holds the inputs constant over the step (omega changes linearly with alpha).",
            "A communication step of more than max_solver_steps_per_step solver steps is refused.",
        ],
    },
    "MotorLoad": {
        "summary": "The mechanical side of an EV e-compressor drive: the rotor's inertia, a PI speed "
                   "controller with a torque limit and anti-windup, a scroll compressor's load torque, "
                   "and the bearings' friction torque fed back from RotorBearing.",
        "equations": [
            "J ω' = T_motor − T_load(ω) − T_bearing tanh(ω / 1 rad/s)",
            "T_motor = clamp(K_p e + K_i ∫e dt, −T_max, T_max),   e = ω_ref − ω",
            "T_load = T_0 tanh(ω / 1 rad/s) + k ω |ω|",
            "integrated by fixed-step RK4 inside each doStep",
        ],
        "sources": [
            "A small EV air-conditioning compressor (about 1.2 kW at 5500 rpm): inertia, load and "
            "speed-loop tuning are estimates for that class, stated in the parameters' defaults",
        ],
        "limits": [
            "No electrical dynamics: the torque follows the controller instantly.",
            "The load torque is a smooth average over the compression cycle, not its pulsation.",
        ],
    },
    "EVCompressor": {
        "summary": "The built-in system as one FMU: MotorLoad (the drive: inertia, PI speed control, the "
                   "compressor's load torque), Unbalance and RotorBearing, with RotorBearing's friction "
                   "torque fed back to MotorLoad, each the native FMU of the same name, stepped by "
                   "fmu-manipulation-toolbox's FMU container at an inner step of 1e-4 s.",
        "equations": [
            "the equations of MotorLoad, Unbalance and RotorBearing (see their documentation)",
            "coupling: Jacobi, as the harness's master: MotorLoad steps in parallel with an inner "
            "container that steps Unbalance, then RotorBearing, so that the unbalance force of the "
            "step's start reaches the bearing within the step; the friction torque reaches the drive "
            "one inner step later",
            "bit for bit `python -m harness simulate --native` at 1e-4 s",
        ],
        "sources": ["fmu-manipulation-toolbox (Renault, BSD-2-Clause): the FMU container"],
        "limits": [
            "A communication step must be a whole number of inner steps (1e-4 s).",
            "RotorBearing's interval outputs (x_p2p, displacement_rms, the friction and power means) "
            "cover its last inner step, not the communication interval; the totals (energy_loss, the "
            "lives) cover the whole run.",
            "No FMU state get/set or serialization.",
        ],
    },
    "Unbalance": {
        "summary": "The rotor's unbalance as a force in the rotor's frame, from an unbalance m·e or an "
                   "ISO 21940-11 balance grade, growing with the speed and lagging while the rotor "
                   "accelerates; and its couple unbalance as a moment in the rotor's frame, by the same law, "
                   "for a rotor that tilts.",
        "equations": [
            "F = U (ω² r̂ − α t̂),   U = m e, or U = m G / ω_s for a balance grade G at service speed ω_s",
            "r̂ along the unbalance (rotor angle + phase), t̂ its tangent",
            "couple: the force pair P = U_c (ω² r̂_c − α t̂_c), r̂_c along rotor angle + couple_phase; "
            "about the fixed axes M_y = P_x, M_x = −P_y",
        ],
        "sources": ["ISO 21940-11:2016 (balance quality grades)"],
        "limits": ["A static unbalance (one plane) and a couple unbalance given apart; a rigid rotor."],
    },
}

_STYLE = ("body{font-family:sans-serif;max-width:70em;margin:2em auto;line-height:1.4}"
          "table{border-collapse:collapse;font-size:90%}td,th{border:1px solid #bbb;padding:2px 6px;"
          "text-align:left;vertical-align:top}th{background:#eee}code,.eq{font-family:monospace}")


def range_text(ranges, name) -> tuple[str, str]:
    if name not in ranges:
        return "", ""
    lower, lower_inclusive, upper, upper_inclusive = ranges[name]
    low = "" if math.isinf(lower) else ("≥ " if lower_inclusive else "> ") + f"{lower:g}"
    high = "" if math.isinf(upper) else ("≤ " if upper_inclusive else "< ") + f"{upper:g}"
    return low, high


def start_text(v):
    """A variable's start as documented: none for what the FMU computes (outputs, calculated parameters)."""
    return "" if v.causality in ("output", "calculatedParameter") else v.start


def _row(cells) -> str:
    return "<tr>" + "".join(f"<td>{html.escape(str(c))}</td>" for c in cells) + "</tr>"


def documentation_html(interface, fmi_version: int, flavour: str) -> bytes:
    """documentation/index.html of one FMU (``flavour``: how it runs, e.g. "native C")."""
    notes = NOTES[interface.name]
    e = html.escape
    start, stop, step = interface.default_experiment
    parts = [
        "<!DOCTYPE html>", '<html lang="en"><head><meta charset="utf-8">',
        f"<title>{e(interface.name)}</title><style>{_STYLE}</style></head><body>",
        f"<h1>{e(interface.name)}</h1>",
        f"<p>{e(interface.description)}</p>",
        f"<p>FMI {fmi_version}.0 co-simulation, {e(flavour)}; version {e(interface.version)}, "
        f"{e(interface.author)}. Default experiment: {start:g} to {stop:g} s, step {step:g} s. "
        "SI units throughout, except where a unit says otherwise.</p>",
        "<h2>The model</h2>", f"<p>{e(notes['summary'])}</p>",
        "<h2>Equations in brief</h2><ul>",
        *[f'<li class="eq">{e(line)}</li>' for line in notes["equations"]], "</ul>",
        "<h2>Variables</h2>",
        "<table><tr><th>name</th><th>causality</th><th>unit</th><th>start</th><th>min</th><th>max</th>"
        "<th>description</th></tr>",
    ]
    for v in interface.variables:
        low, high = range_text(interface.ranges, v.name)
        parts.append(_row((v.name, causality_of(v, interface, fmi_version), v.unit or "1", start_text(v), low, high,
                           v.description)))
    if fmi_version == 3:
        for a in interface.arrays:
            parts.append(_row((f"{a.name}[{a.dimension}]", a.causality, a.unit or "1", "", "", "",
                               a.description)))
    parts += ["</table>", "<h2>Sources</h2><ul>", *[f"<li>{e(s)}</li>" for s in notes["sources"]], "</ul>",
              "<h2>Limits</h2><ul>", *[f"<li>{e(s)}</li>" for s in notes["limits"]], "</ul>",
              "</body></html>", ""]
    return "\n".join(parts).encode("utf-8")


# --- the icon --------------------------------------------------------------------------------

ICON_SIZE = 128
_SUPERSAMPLE = 4
_STEEL, _DARK, _ACCENT = (0.62, 0.66, 0.72), (0.25, 0.28, 0.33), (0.85, 0.35, 0.10)


def _grid():
    n = ICON_SIZE * _SUPERSAMPLE
    c = (np.arange(n) + 0.5) / n * 2.0 - 1.0       # -1 .. 1 across the icon
    return np.meshgrid(c, -c)


def _disc(x, y, cx, cy, r):
    return (x - cx) ** 2 + (y - cy) ** 2 <= r * r


def _shapes(name, x, y):
    """(mask, colour) layers, back to front, on the [-1, 1] square."""
    radius = np.hypot(x, y)
    if name == "RotorBearing":
        balls = np.zeros_like(x, dtype=bool)
        for j in range(9):
            a = 2.0 * math.pi * j / 9 + math.pi / 2
            balls |= _disc(x, y, 0.64 * math.cos(a), 0.64 * math.sin(a), 0.15)
        return [((radius <= 0.97) & (radius >= 0.80), _STEEL), (balls, _DARK),
                ((radius <= 0.48) & (radius >= 0.30), _STEEL), (radius <= 0.18, _ACCENT)]
    if name == "MotorLoad":
        angle = np.arctan2(y, x)
        teeth = (radius <= 0.97) & (radius >= 0.62) & (np.cos(12 * angle) > -0.2)
        return [((radius <= 0.97) & (radius >= 0.80), _STEEL), (teeth, _STEEL),
                ((radius <= 0.55) & (radius >= 0.20), _DARK), (radius <= 0.12, _ACCENT)]
    if name == "TwoBearingRotor":    # a shaft between two bearings, seen from the side
        shaft = (np.abs(y) <= 0.16) & (np.abs(x) <= 0.97)
        core_ = (np.abs(y) <= 0.45) & (np.abs(x) <= 0.30)
        layers = [(shaft, _STEEL), (core_, _ACCENT)]
        for cx in (-0.62, 0.62):
            layers += [((np.abs(x - cx) <= 0.13) & (np.abs(y) <= 0.80) & (np.abs(y) >= 0.18), _STEEL),
                       (_disc(x, y, cx, 0.47, 0.12) | _disc(x, y, cx, -0.47, 0.12), _DARK)]
        return layers
    if name == "EVCompressor":    # the drive's stator around the bearing
        angle = np.arctan2(y, x)
        teeth = (radius <= 0.97) & (radius >= 0.74) & (np.cos(12 * angle) > -0.2)
        bearing = _shapes("RotorBearing", x / 0.66, y / 0.66)
        return [((radius <= 0.97) & (radius >= 0.86), _STEEL), (teeth, _STEEL)] + bearing
    if name == "Unbalance":
        arrow = (np.abs(y - 0.55) <= 0.05) & (x >= 0.15) & (x <= 0.75) | \
                ((x >= 0.70) & (x <= 0.95) & (np.abs(y - 0.55) <= 0.2 * (0.95 - x) / 0.25))
        return [(radius <= 0.80, _STEEL), (radius <= 0.12, _DARK),
                (_disc(x, y, 0.0, 0.55, 0.17), _ACCENT), (arrow, _ACCENT)]
    raise KeyError(f"no icon for {name!r}")


def icon_rgba(name: str) -> np.ndarray:
    """The icon as a (size, size, 4) uint8 array, antialiased by supersampling."""
    x, y = _grid()
    rgba = np.zeros(x.shape + (4,))
    for mask, colour in _shapes(name, x, y):
        rgba[mask] = (*colour, 1.0)
    s = _SUPERSAMPLE
    rgba = rgba.reshape(ICON_SIZE, s, ICON_SIZE, s, 4).mean(axis=(1, 3))
    colour = np.where(rgba[..., 3:] > 0, rgba[..., :3] / np.maximum(rgba[..., 3:], 1e-12), 0.0)
    return np.round(np.concatenate([colour, rgba[..., 3:]], axis=-1) * 255.0).astype(np.uint8)


def _png(rgba: np.ndarray) -> bytes:
    height, width, _ = rgba.shape
    raw = b"".join(b"\x00" + rgba[row].tobytes() for row in range(height))

    def chunk(kind: bytes, data: bytes) -> bytes:
        return struct.pack(">I", len(data)) + kind + data + struct.pack(">I", zlib.crc32(kind + data))

    return (b"\x89PNG\r\n\x1a\n" + chunk(b"IHDR", struct.pack(">IIBBBBB", width, height, 8, 6, 0, 0, 0))
            + chunk(b"IDAT", zlib.compress(raw, 9)) + chunk(b"IEND", b""))


def icon_png(name: str) -> bytes:
    return _png(icon_rgba(name))


def icon_path(fmi_version: int) -> str:
    return "model.png" if fmi_version == 2 else "terminalsAndIcons/icon.png"


def extra_files(interface, fmi_version: int, flavour: str) -> dict[str, bytes]:
    """Archive path -> content of the documentation and the icon."""
    return {"documentation/index.html": documentation_html(interface, fmi_version, flavour),
            icon_path(fmi_version): icon_png(interface.name)}
