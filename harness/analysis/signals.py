"""Post-processing: spectra, peaks and their names, Poincaré sections, the
classification of motion.  Pure functions: arrays in, arrays and
dataclasses out, nothing drawn or written."""
from __future__ import annotations

import math
from dataclasses import asdict, dataclass, field
from fractions import Fraction

import numpy as np

from harness.errors import UserError


def settled_mask(time: np.ndarray, transient: float) -> np.ndarray:
    """Samples after the transient cut; refuses a cut that leaves too little."""
    mask = time >= time[0] + transient
    if mask.sum() < 16:
        raise UserError(f"transient = {transient!r} s leaves {int(mask.sum())} samples of a run of "
                        f"{time[-1] - time[0]:.6g} s: too few to analyse")
    return mask


def settled_samples(time, signal, transient: float, what: str):
    """(t, signal, sample interval) of the samples after the transient cut, which must be
    equally spaced (``what`` names the analysis in the refusal)."""
    time, signal = np.asarray(time, float), np.asarray(signal, float)
    mask = settled_mask(time, transient)
    t, s = time[mask], signal[mask]
    dt = np.diff(t)
    if not np.allclose(dt, dt[0], rtol=1e-6, atol=0):
        raise UserError(f"{what} needs equally spaced samples")
    return t, s, dt[0]


# -- spectrum ---------------------------------------------------------------------
@dataclass
class Spectrum:
    frequency: np.ndarray      # Hz
    amplitude: np.ndarray      # same unit as the signal: a sine of amplitude A reads A
    resolution: float          # Hz, 1/(window length), before zero padding


def amplitude_spectrum(time, signal, transient: float = 0.0, pad: int = 1) -> Spectrum:
    """One-sided amplitude spectrum of the settled part of ``signal``.

    The mean is removed, a Hann window applied and its coherent gain
    (sum of the window) divided out, so a sine of amplitude A at a bin reads
    A.  ``pad`` > 1 zero-pads to pad times the length (finer frequency grid,
    same resolution).
    """
    _, s, dt = settled_samples(time, signal, transient, "the spectrum")
    if pad < 1 or int(pad) != pad:
        raise UserError(f"pad = {pad!r} is not allowed: must be an integer >= 1")
    from scipy.fft import rfft      # numpy's pocketfft bit for bit, with its plans cached: a run's
    window = np.hanning(s.size)     # lengths repeat, and 4 x 25001 points needs Bluestein's method
    n = int(pad) * s.size
    spectrum = rfft((s - s.mean()) * window, n=n)
    amplitude = 2.0 * np.abs(spectrum) / window.sum()
    amplitude[0] /= 2.0
    return Spectrum(np.fft.rfftfreq(n, dt), amplitude, 1.0 / (s.size * dt))


# -- peaks and their names --------------------------------------------------------
@dataclass
class Peak:
    f_hz: float
    amp: float
    label: str


def _name(fraction: Fraction, base: str) -> str:
    p, q = fraction.numerator, fraction.denominator
    head = "" if p == 1 else f"{p} "
    return f"{head}{base}" + (f"/{q}" if q > 1 else "")


def label_frequency(f: float, f_rot: float | None, f_vc: float | None, tolerance: float,
                    max_denominator: int = 6) -> str:
    """Name ``f`` as the simplest multiple p/q of f_vc or f_rot, or combination
    m f_vc ± k f_rot, within ``tolerance`` (Hz): e.g. 'f_vc', '2 f_vc',
    '8 f_vc/5', '3 f_rot', 'f_vc + 2 f_rot'; '' if nothing simple fits.
    Simplest means the smallest p + q (or m + k + 1); f_vc before f_rot."""
    candidates = []     # (complexity, f_rot-based, label)
    for base_name, base in (("f_vc", f_vc), ("f_rot", f_rot)):
        if not base:
            continue
        for q in range(1, max_denominator + 1):
            p = round(f / base * q)
            if p >= 1 and math.gcd(p, q) == 1 and abs(f - p * base / q) <= tolerance:
                candidates.append((p + q, base_name != "f_vc", _name(Fraction(p, q), base_name)))
    if f_vc and f_rot:
        for m in range(1, 4):
            for k in range(1, 4):
                for sign in (+1, -1):
                    if abs(f - (m * f_vc + sign * k * f_rot)) <= tolerance:
                        vc = "f_vc" if m == 1 else f"{m} f_vc"
                        rot = "f_rot" if k == 1 else f"{k} f_rot"
                        candidates.append((m + k + 1, False, f"{vc} {'+' if sign > 0 else '-'} {rot}"))
    return min(candidates)[2] if candidates else ""


def find_peaks(spectrum: Spectrum, f_rot=None, f_vc=None, count: int = 5, f_min: float | None = None) -> list[Peak]:
    """The ``count`` largest local maxima, refined by parabolic interpolation,
    each labelled (see ``label_frequency``, tolerance 1.5 resolution bins)."""
    from scipy.signal import find_peaks as local_maxima
    f, a = spectrum.frequency, spectrum.amplitude
    f_min = spectrum.resolution * 2 if f_min is None else f_min
    step = f[1] - f[0]
    # a peak must stand out by 1 % of the largest; within 3 resolution bins
    # only the larger one counts (the Hann window's sidelobes lie there, at -31 dB)
    index, _ = local_maxima(a, prominence=0.01 * a[f >= f_min].max() if np.any(f >= f_min) else 0.0,
                            distance=max(1, int(round(3 * spectrum.resolution / step))))
    index = [i for i in index if f[i] >= f_min and 0 < i < len(a) - 1]
    peaks = []
    for i in sorted(index, key=lambda i: -a[i])[:count]:
        y0, y1, y2 = a[i - 1], a[i], a[i + 1]
        denominator = y0 - 2 * y1 + y2
        shift = 0.5 * (y0 - y2) / denominator if denominator < 0 else 0.0
        freq = f[i] + shift * step
        amp = y1 - 0.25 * (y0 - y2) * shift
        peaks.append(Peak(float(freq), float(amp), label_frequency(freq, f_rot, f_vc, 1.5 * spectrum.resolution)))
    return peaks


def amplitude_at(spectrum: Spectrum, frequency: float) -> float:
    """Largest amplitude within one resolution bin of ``frequency``."""
    near = np.abs(spectrum.frequency - frequency) <= spectrum.resolution
    return float(spectrum.amplitude[near].max())


def line_phasor(time, signal, frequency: float, transient: float = 0.0) -> complex:
    """The line at ``frequency`` of the settled part as A e^{i phi}, the signal's component
    A cos(2 pi f t + phi): the Hann-windowed Fourier sum at exactly ``frequency``, its window's sum
    divided out (a sine of amplitude A reads A wherever its frequency falls between the bins)."""
    t, s, _ = settled_samples(time, signal, transient, "a line's phase")
    window = np.hanning(s.size)
    return complex(2.0 * np.sum(window * (s - s.mean()) * np.exp(-2j * np.pi * frequency * t)) / window.sum())


# -- Poincaré sections -----------------------------------------------------------
@dataclass
class Section:
    time: np.ndarray
    x: np.ndarray
    y: np.ndarray
    vx: np.ndarray
    vy: np.ndarray


def _hermite(p0, m0, p1, m1, s, h):
    s2, s3 = s * s, s * s * s
    value = (2 * s3 - 3 * s2 + 1) * p0 + (s3 - 2 * s2 + s) * h * m0 + (-2 * s3 + 3 * s2) * p1 + (s3 - s2) * h * m1
    slope = ((6 * s2 - 6 * s) * p0 + (3 * s2 - 4 * s + 1) * h * m0 + (-6 * s2 + 6 * s) * p1
             + (3 * s2 - 2 * s) * h * m1) / h
    return value, slope


def poincare_section(time, x, y, vx, vy, angle, period: float = 2 * math.pi, angle_rate=None,
                     transient: float = 0.0) -> Section:
    """Samples where ``angle`` crosses k*period (k integer), interpolated; the
    angle may run either way (a negative speed turns it backwards).

    The crossing instant is found on the angle (cubic Hermite with
    ``angle_rate``, e.g. the speed, when given; linear otherwise), and the
    state there by cubic Hermite interpolation of x, y with their velocities:
    right for a varying speed and independent of the sampling step.
    """
    time, angle = np.asarray(time, float), np.asarray(angle, float)
    mask = settled_mask(time, transient)
    # a crossing forwards is a rise of floor(angle/period), one backwards a fall of
    # ceil(angle/period): either way the sample that reaches k*period counts it
    floor, ceil = np.floor(angle / period), np.ceil(angle / period)
    rise, fall = floor[1:] - floor[:-1], ceil[1:] - ceil[:-1]
    crossed = np.where(rise > 0, rise, np.minimum(fall, 0.0))
    k = np.nonzero(mask[1:] & (crossed != 0))[0]
    if len(k) and np.any(np.abs(crossed[k]) > 1):
        raise UserError("the angle advances by more than one section period between samples: "
                        "record more often")
    target = np.where(crossed[k] > 0, floor[k + 1], ceil[k + 1]) * period
    h = time[k + 1] - time[k]
    a0, a1 = angle[k], angle[k + 1]
    s = (target - a0) / (a1 - a0)
    if angle_rate is not None:
        w0, w1 = np.asarray(angle_rate, float)[k], np.asarray(angle_rate, float)[k + 1]
        for _ in range(4):    # Newton on the Hermite angle
            value, slope = _hermite(a0, w0, a1, w1, s, h)
            s = np.clip(s - (value - target) / (slope * h), 0.0, 1.0)
    out = [time[k] + s * h]
    for position, velocity in ((x, vx), (y, vy)):
        p, v = np.asarray(position, float), np.asarray(velocity, float)
        value, slope = _hermite(p[k], v[k], p[k + 1], v[k + 1], s, h)
        out += [value, slope]
    t_s, xs, vxs, ys, vys = out
    return Section(t_s, xs, ys, vxs, vys)


# -- classification (Table 2) ---------------------------------------------------------
#: a largest Lyapunov exponent above this [1/s] is chaos (regular motion of the
#: damped rotor sits near -c/2m = -83 /s; numerical noise is well below 1 /s)
LYAPUNOV_CHAOS = 1.0


@dataclass
class MotionClass:
    motion_class: str            # synchronous, nT-periodic, quasi-periodic, chaotic
    n_points: int
    n_distinct: int              # distinct points at the tolerance (capped at max_period + 1)
    tolerance: float             # absolute, in the signal's unit
    k_01: float | None = None    # Gottwald-Melbourne 0-1 test (None when periodic or too few points)
    lyapunov: float | None = None  # largest Lyapunov exponent [1/s], when given
    decided_by: str = "section"  # section (distinct points), lyapunov, or 0-1 test
    extra: dict = field(default_factory=dict)

    def as_dict(self):
        return asdict(self)


def zero_one_test(phi, n_c: int = 100, seed: int = 1) -> float:
    """Gottwald & Melbourne's 0-1 test for chaos (the modified, regression-free
    version with the correlation method): about 0 for regular (periodic or
    quasi-periodic) dynamics, about 1 for chaotic, from a scalar sequence."""
    from harness.analysis.kernels import mean_square_displacements
    phi = np.asarray(phi, float)
    n_total = phi.size
    if n_total < 100:
        raise UserError(f"the 0-1 test needs at least 100 samples, got {n_total}")
    n_cut = n_total // 10
    mean = phi.mean()
    j = np.arange(1, n_total + 1)
    n = np.arange(1, n_cut + 1)
    cs = np.random.default_rng(seed).uniform(math.pi / 5, 4 * math.pi / 5, n_c)
    # the translation variables of every c at once (row by row the products and sums of one c)
    angle = cs[:, None] * j
    p = np.cumsum(phi * np.cos(angle), axis=1)
    q = np.cumsum(phi * np.sin(angle), axis=1)
    msd = np.empty((n_c, n_cut))
    mean_square_displacements(p, q, n_cut, msd)
    values = []
    for c, m in zip(cs, msd):
        d = m - mean ** 2 * (1 - np.cos(n * c)) / (1 - math.cos(c))
        if np.std(d) == 0.0:
            values.append(0.0)
            continue
        values.append(np.corrcoef(n, d)[0, 1])
    return float(np.median(values))


def classify(points: np.ndarray, orbit_size: float, rel_tol: float = 1e-3, max_period: int = 16,
             lyapunov: float | None = None) -> MotionClass:
    """Classify section points (rows (x, y), in sequence) as the paper's Table 2:
    one point: synchronous; n points visited in turn: nT-periodic; otherwise
    quasi-periodic or chaotic, told apart by the largest Lyapunov exponent
    when it is given (chaos above LYAPUNOV_CHAOS), else by the 0-1 test
    (chaos for K > 0.5; it needs 100 points, and a few hundred to be sure)."""
    points = np.atleast_2d(np.asarray(points, float))
    if len(points) < 2:
        raise UserError(f"{len(points)} section points: too few to classify")
    tol = rel_tol * orbit_size if orbit_size > 0 else 1e-30
    from harness.analysis.kernels import section_labels
    seq = np.empty(len(points), np.int64)
    count = section_labels(points, tol, max_period + 1, seq)    # distinct points, up to max_period + 1
    n_distinct = count if count >= 0 else max_period + 1
    if count >= 0:
        if n_distinct == 1:
            return MotionClass("synchronous", len(points), 1, tol, lyapunov=lyapunov)
        period = n_distinct
        if len(seq) > 2 * period and np.all(seq[period:] == seq[:-period]):
            return MotionClass(f"{period}T-periodic", len(points), n_distinct, tol, lyapunov=lyapunov)
    k = zero_one_test(points[:, 0]) if len(points) >= 100 else None
    if lyapunov is not None:
        return MotionClass("chaotic" if lyapunov > LYAPUNOV_CHAOS else "quasi-periodic", len(points), n_distinct,
                           tol, k, lyapunov, "lyapunov")
    if k is None:
        return MotionClass("undetermined (too few points for the 0-1 test)", len(points), n_distinct, tol)
    return MotionClass("chaotic" if k > 0.5 else "quasi-periodic", len(points), n_distinct, tol, k, None, "0-1 test")


# -- envelope analysis (bearing diagnostics) -------------------------------------------
@dataclass
class Band:
    low: float                 # Hz
    high: float                # Hz
    kurtosis: float | None     # spectral kurtosis at the band's centre (None when given)
    window: int | None = None  # STFT window length [samples] that found it


def spectral_kurtosis_band(signal, fs: float, min_frequency: float = 1000.0, max_frequency: float = 20000.0,
                           windows=(32, 64, 128, 256)) -> Band:
    """The frequency band where the signal is most impulsive: a kurtogram-lite.

    For each STFT window length Nw (Hann, 75 % overlap) the spectral kurtosis
    SK(f) = <|X|^4>/<|X|^2>^2 - 2 of every frequency bin (Antoni 2006, "The
    spectral kurtosis: a useful tool for characterising non-stationary signals",
    Mech. Syst. Signal Process. 20, 282-307); the bin of largest SK over all
    window lengths, with the band between ``min_frequency`` and ``max_frequency``
    (an accelerometer's useful range) and below 0.9 of Nyquist, gives the band:
    its centre +- one bin spacing fs/Nw."""
    from scipy.signal import stft
    signal = np.asarray(signal, float)
    best = None
    for nw in windows:
        if signal.size < 4 * nw:
            continue
        f, _, z = stft(signal - signal.mean(), fs=fs, window="hann", nperseg=nw, noverlap=3 * nw // 4,
                       boundary=None, padded=False)
        power = np.abs(z) ** 2
        mean_power = power.mean(axis=1)
        with np.errstate(invalid="ignore", divide="ignore"):
            sk = (power ** 2).mean(axis=1) / mean_power ** 2 - 2.0
        df = fs / nw
        ok = (f - df >= min_frequency) & (f + df <= min(max_frequency, 0.45 * fs)) & np.isfinite(sk)
        if not np.any(ok):
            continue
        i = np.flatnonzero(ok)[np.argmax(sk[ok])]
        if best is None or sk[i] > best.kurtosis:
            best = Band(float(f[i] - df), float(f[i] + df), float(sk[i]), nw)
    if best is None:
        raise UserError(f"no band in [{min_frequency:g}, {max_frequency:g}] Hz fits the signal "
                        f"({signal.size} samples at {fs:g} Hz)")
    return best


@dataclass
class EnvelopeSpectrum:
    frequency: np.ndarray      # Hz
    amplitude: np.ndarray      # the signal's unit (amplitude spectrum of the envelope)
    resolution: float          # Hz
    band: Band


def envelope_spectrum(time, signal, band: tuple[float, float] | None = None, transient: float = 0.0,
                      min_frequency: float = 1000.0, max_frequency: float | None = 2000.0) -> EnvelopeSpectrum:
    """Envelope spectrum: band-pass ``signal`` (4th-order Butterworth, forward and
    backward), its Hilbert envelope, the amplitude spectrum of that envelope (mean
    removed, Hann window, see amplitude_spectrum).  ``band`` (low, high) [Hz], or
    None: the band of largest spectral kurtosis above ``min_frequency``.  The
    spectrum is returned up to ``max_frequency`` (None: all of it)."""
    from scipy.signal import butter, hilbert, sosfiltfilt
    t, s, dt = settled_samples(time, signal, transient, "the envelope spectrum")
    fs = 1.0 / dt
    if band is None:
        chosen = spectral_kurtosis_band(s, fs, min_frequency)
    else:
        low, high = float(band[0]), float(band[1])
        if not (0.0 < low < high < 0.5 * fs):
            raise UserError(f"band = ({low:g}, {high:g}) Hz is not allowed: must satisfy 0 < low < high < "
                            f"{0.5 * fs:g} Hz (half the sample rate)")
        chosen = Band(low, high, None)
    sos = butter(4, [chosen.low, chosen.high], btype="bandpass", fs=fs, output="sos")
    envelope = np.abs(hilbert(sosfiltfilt(sos, s - s.mean())))
    spectrum = amplitude_spectrum(t, envelope)
    keep = slice(None) if max_frequency is None else spectrum.frequency <= max_frequency
    return EnvelopeSpectrum(spectrum.frequency[keep], spectrum.amplitude[keep], spectrum.resolution, chosen)


def noise_floor(spectrum, frequency: float, width: float = 30.0) -> float:
    """The spectrum's median amplitude within ``width`` Hz either side of ``frequency``."""
    near = np.abs(spectrum.frequency - frequency) <= width
    return float(np.median(spectrum.amplitude[near]))


@dataclass
class FaultLine:
    name: str                  # e.g. "BPFO", "2 BPFO", "BPFI + f_rot"
    expected_hz: float
    found_hz: float
    amplitude: float
    ratio: float               # found / expected
    snr: float                 # amplitude over the noise floor about it

    def as_dict(self):
        return asdict(self)


def _line_near(spectrum, frequency: float, tolerance: float):
    """(frequency, amplitude) of the largest sample within ``tolerance`` Hz of ``frequency``,
    refined by parabolic interpolation."""
    f, a = spectrum.frequency, spectrum.amplitude
    near = np.flatnonzero(np.abs(f - frequency) <= tolerance)
    if near.size == 0:
        return float("nan"), 0.0
    i = near[np.argmax(a[near])]
    if 0 < i < a.size - 1 and a[i] >= a[i - 1] and a[i] >= a[i + 1]:
        y0, y1, y2 = a[i - 1], a[i], a[i + 1]
        d = y0 - 2 * y1 + y2
        shift = 0.5 * (y0 - y2) / d if d < 0 else 0.0
        return float(f[i] + shift * (f[1] - f[0])), float(y1 - 0.25 * (y0 - y2) * shift)
    return float(f[i]), float(a[i])


def fault_lines(spectrum, frequencies: dict[str, float], f_rot: float, harmonics: int = 3,
                tolerance: float = 0.01, sidebands: dict[str, float] | None = None) -> dict[str, list[dict]]:
    """For each named kinematic frequency (e.g. FTF, BPFO, BPFI, BSF [Hz]), the line
    found nearest to it and to its first ``harmonics`` harmonics in ``spectrum``: the
    largest within ``tolerance`` (relative) of k*f, with its ratio to k*f and its
    height over the noise floor there.  ``sidebands`` (name -> spacing) adds the
    lines at k*f +- spacing: the modulation a diagnostician looks for (f_rot for
    the inner race, FTF for a ball).  Also returns 2 BSF's (a ball defect strikes
    both races: its line is at 2 BSF) under BSF's harmonics."""
    sidebands = sidebands or {}
    out = {}
    for name, base in frequencies.items():
        lines = []
        for k in range(1, harmonics + 1):
            centre = k * base
            wanted = [(("" if k == 1 else f"{k} ") + name, centre)]
            if name in sidebands:
                spacing = sidebands[name]
                label = "f_rot" if spacing == f_rot else "FTF"
                wanted += [(f"{wanted[0][0]} - {label}", centre - spacing), (f"{wanted[0][0]} + {label}", centre + spacing)]
            for label, expected in wanted:
                found, amp = _line_near(spectrum, expected, max(tolerance * expected, spectrum.resolution))
                floor = noise_floor(spectrum, expected)
                lines.append(FaultLine(label, float(expected), found, amp, found / expected,
                                       amp / floor if floor > 0 else float("inf")).as_dict())
        out[name] = lines
    return out
