"""mixtool: the libmix library from Python.

Volumetrics, gradations and blends, gyratory compaction curves, master curves, ANOVA
with Tukey letter displays, correlation matrices and the DEM prediction of the
compaction curve. Inputs are NumPy arrays, lists or pandas columns (anything
sequence-like); results are small objects with attributes and ``to_dict()``; library
errors raise ``mixtool.Error`` (``InputError``, ``NumericalError``, ``IoError``) with
the library's message.

    >>> import mixtool
    >>> r = mixtool.anova([1.0, 1.2, 0.9, 2.0, 2.1, 1.9], ["A", "A", "A", "B", "B", "B"])
    >>> round(r.f, 3), r.p < 0.05
    (84.1, True)
"""
from __future__ import annotations

from collections.abc import Mapping

import numpy as np

from . import _mixtool
from ._mixtool import Error, InputError, IoError, NumericalError
from ._results import (AnovaResult, BlendResult, CompactionModelFit, CompactionResult, CorrelationResult,
                       DemResult, DemRun, GradationResult, MasterCurveFit, MasterCurvePrediction, PairwiseResult,
                       Record, VolumetricsResult)

__version__ = _mixtool.__version__
for _e in (Error, InputError, NumericalError, IoError):
    _e.__module__ = __name__  # shown as mixtool.InputError
del _e

__all__ = [
    "Error", "InputError", "NumericalError", "IoError",
    "anova", "anova_summary", "tukey", "tukey_summary", "pearson", "pearson_r",
    "volumetrics", "gradation", "blend", "compaction", "compaction_model", "compaction_models",
    "fit_master_curve", "predict", "dem",
    "Record", "AnovaResult", "PairwiseResult", "CorrelationResult", "VolumetricsResult", "GradationResult",
    "BlendResult", "CompactionResult", "CompactionModelFit", "MasterCurveFit", "MasterCurvePrediction",
    "DemResult", "DemRun",
]


# ---- inputs -----------------------------------------------------------------------

def _numbers(x, what):
    """A 1-D list of floats from a sequence, NumPy array or pandas column (NaN for NA)."""
    if hasattr(x, "to_numpy"):  # pandas Series / Index
        x = x.to_numpy(dtype=float, na_value=np.nan)
    try:
        a = np.asarray(x, dtype=float)
    except (TypeError, ValueError) as e:
        raise InputError(f"{what}: not a sequence of numbers ({e})") from None
    if a.ndim != 1:
        raise InputError(f"{what}: expected a 1-D sequence of numbers, got an array of shape {a.shape}")
    return a.tolist()


def _labels(x, what):
    if hasattr(x, "tolist"):
        x = x.tolist()
    if isinstance(x, (str, bytes)):
        raise InputError(f"{what}: expected a sequence of labels, not a string")
    return list(x)


def _codes(groups, n):
    """Group codes by first appearance (as the CSV reader numbers them) and level names."""
    labels = _labels(groups, "groups")
    if len(labels) != n:
        raise InputError(f"values and groups must have the same length (got {n} and {len(labels)})")
    index, names, codes = {}, [], []
    for i, g in enumerate(labels):
        if g is None or (isinstance(g, float) and g != g):
            raise InputError(f"groups: missing group label at position {i}")
        name = str(g)
        if name not in index:
            index[name] = len(names)
            names.append(name)
        codes.append(index[name])
    return codes, names


def _grouped(values, groups):
    """(values, codes, names) from values + labels, or from a mapping name -> values."""
    if groups is None:
        if not isinstance(values, Mapping) and not hasattr(values, "columns"):
            raise InputError("give groups (one label per value), or values as a mapping of group name -> values")
        names = [str(k) for k in (values.columns if hasattr(values, "columns") else values.keys())]
        keys = list(values.columns if hasattr(values, "columns") else values.keys())
        flat, codes = [], []
        for i, k in enumerate(keys):
            v = [y for y in _numbers(values[k], f"group '{names[i]}'") if y == y]  # a DataFrame pads with NaN
            flat += v
            codes += [i] * len(v)
        return flat, codes, names
    v = _numbers(values, "values")
    codes, names = _codes(groups, len(v))
    return v, codes, names


def _whole(x, what):
    out = []
    for v in _numbers(x, what):
        if not (v == v and v >= 1 and v == int(v)):
            raise InputError(f"{what}: group size must be a whole number >= 1, not {v}")
        out.append(int(v))
    return out


def _summary_sd(mean, sd, cv_pct):
    if (sd is None) == (cv_pct is None):
        raise InputError("give exactly one of sd or cv_pct")
    if sd is not None:
        return _numbers(sd, "sd")
    # CV, % of the mean, as `mixtool anova --cv`
    return [c / 100.0 * abs(m) for c, m in zip(_numbers(cv_pct, "cv_pct"), mean)]


# ---- statistics ---------------------------------------------------------------------

def anova(values, groups=None, alpha=0.05):
    """One-way ANOVA of raw observations.

    values: the observations; groups: one label per value (levels in order of first
    appearance). Or values = {group: observations} (a dict or a DataFrame of columns).
    Returns an AnovaResult: groups (name, n, mean, sd), ss_/df_/ms_ between, within
    and total, f, p, f_crit, alpha, brown_forsythe and welch (None when not defined).
    """
    v, codes, names = _grouped(values, groups)
    return AnovaResult(_mixtool.anova(v, codes, names, float(alpha)))


def anova_summary(names, n, mean, sd=None, cv_pct=None, sd_type="sample", alpha=0.05):
    """One-way ANOVA from per-group n, mean and SD (or CV, % of the mean).

    sd_type: 'sample' (n - 1 denominator) or 'population' (n, spreadsheets' STDEV.P).
    """
    m = _numbers(mean, "mean")
    return AnovaResult(_mixtool.anova_summary([str(x) for x in _labels(names, "names")], _whole(n, "n"), m,
                                              _summary_sd(m, sd, cv_pct), sd_type, float(alpha)))


def tukey(values, groups=None, alpha=0.05, method="tukey"):
    """All-pairs comparisons with the compact letter display.

    method: 'tukey' (Tukey-Kramer after the one-way ANOVA) or 'games-howell'.
    Returns a PairwiseResult: groups, pairs (a, b, diff, se, lwr, upr, q, df, p_adj,
    significant), letters {group: letters}, mse, df_error, q_crit (Tukey only).
    """
    v, codes, names = _grouped(values, groups)
    return PairwiseResult(_mixtool.tukey(v, codes, names, float(alpha), method))


def tukey_summary(names, n, mean, sd=None, cv_pct=None, sd_type="sample", alpha=0.05, method="tukey"):
    """tukey() from per-group n, mean and SD (or CV, %)."""
    m = _numbers(mean, "mean")
    return PairwiseResult(_mixtool.tukey_summary([str(x) for x in _labels(names, "names")], _whole(n, "n"), m,
                                                 _summary_sd(m, sd, cv_pct), sd_type, float(alpha), method))


def pearson(data, names=None, method="pearson"):
    """Correlation matrix (pairwise-complete over NaN) with n and two-sided p per pair.

    data: a mapping name -> values (dict or DataFrame), or a list of variables (then
    names, default x0, x1, ...). method: 'pearson' or 'spearman'. Returns a
    CorrelationResult: columns, method, r, p, n (square arrays).
    """
    if isinstance(data, Mapping) or hasattr(data, "columns"):
        keys = list(data.columns if hasattr(data, "columns") else data.keys())
        variables = [_numbers(data[k], f"column '{k}'") for k in keys]
        names = [str(k) for k in keys] if names is None else [str(x) for x in names]
    else:
        variables = [_numbers(v, f"variable {i}") for i, v in enumerate(data)]
        names = [f"x{i}" for i in range(len(variables))] if names is None else [str(x) for x in names]
    if len(names) != len(variables):
        raise InputError(f"{len(names)} names for {len(variables)} variables")
    return CorrelationResult(_mixtool.correlation(variables, names, method))


def pearson_r(x, y):
    """Pearson's r of two equally long sequences."""
    return _mixtool.pearson_r(_numbers(x, "x"), _numbers(y, "y"))


# ---- materials ----------------------------------------------------------------------

_VOLUMETRIC_FIELDS = ("gmm", "gmb", "gb", "pb_pct", "gsb", "gse", "p0075_pct", "ps_pct", "pba_pct", "pbe_pct",
                      "va_pct", "vma_pct", "vfa_pct")


def volumetrics(name="specimen", *, gse_from_gmm=False, nmas_mm=None, traffic_million_esals=None, **values):
    """Volumetric properties of one specimen from any sufficient subset of inputs.

    Keywords (gravities dimensionless, percentages by mass of mix, Pba of aggregate):
    gmm, gmb, gb, pb_pct, gsb, gse, p0075_pct, and stated values ps_pct, pba_pct,
    pbe_pct, va_pct (or vtm_pct), vma_pct, vfa_pct. gse_from_gmm: compute Gse from
    Gmm, Pb and Gb even when Gse is given. nmas_mm / traffic_million_esals add the
    AASHTO M 323 criteria. None or NaN (a pandas NA) is a value not given. Returns a VolumetricsResult (each quantity, origins,
    gse_from_gmm, discrepancies, criteria).
    """
    if "vtm_pct" in values:
        if "va_pct" in values:
            raise InputError("give va_pct or vtm_pct, not both")
        values["va_pct"] = values.pop("vtm_pct")
    unknown = sorted(set(values) - set(_VOLUMETRIC_FIELDS))
    if unknown:
        raise InputError(f"unknown volumetric field(s) {', '.join(unknown)} (fields: {', '.join(_VOLUMETRIC_FIELDS)})")
    args = {k: _optional(values.get(k), k) for k in _VOLUMETRIC_FIELDS}
    return VolumetricsResult(_mixtool.volumetrics(str(name), gse_from_gmm_first=bool(gse_from_gmm),
                                                  nmas_mm=nmas_mm, traffic_million_esals=traffic_million_esals,
                                                  **args))


def _optional(v, what):
    """A number, or None for None / NaN (not given)."""
    if v is None:
        return None
    try:
        f = float(v)
    except (TypeError, ValueError):
        raise InputError(f"{what}: {v!r} is not a number") from None
    return None if f != f else f


def _sizes(x, what):
    """Sieve sizes in mm; text items are sieve names ("#4", "1/2in", "600um")."""
    labels = _labels(x, what)
    if any(isinstance(s, str) for s in labels):
        return [_mixtool.parse_sieve(s) if isinstance(s, str) else float(s) for s in labels]
    return _numbers(labels, what)


def _gradation_arrays(g, what):
    """(sizes, passing) of a GradationResult, a (sizes, passing) pair or a mapping."""
    if isinstance(g, (GradationResult, BlendResult)):
        return list(g.to_dict()["size_mm"]), list(g.to_dict()["percent_passing"])
    if isinstance(g, Mapping) or hasattr(g, "columns"):
        size = next((k for k in ("size_mm", "sieve_mm", "sieve") if k in g), None)
        if size is None or "percent_passing" not in g:
            raise InputError(f"{what}: needs size_mm (or sieve_mm, sieve) and percent_passing")
        return _sizes(g[size], f"{what}: {size}"), _numbers(g["percent_passing"], f"{what}: percent_passing")
    try:
        sizes, passing = g
    except (TypeError, ValueError):
        raise InputError(f"{what}: give a gradation as (sizes_mm, percent_passing), a mapping or a GradationResult") from None
    return _sizes(sizes, f"{what}: sizes"), _numbers(passing, f"{what}: percent_passing")


def gradation(size_mm, percent_passing=None, name="gradation", *, nmas_mm=None, nmps_mm=None, pbe_pct=None,
              pb_pct=None, gb=None):
    """Properties of a gradation: Superpave NMAS and maximum size, M 323 control points,
    Bailey ratios, fineness modulus, surface area, P0.075 and (with pbe_pct and gb) the
    film thickness.

    size_mm: sieve sizes in mm or names ("#4", "1/2in"); or one argument that is a
    mapping / (sizes, passing) pair. nmas_mm: the NMAS for the control points (default:
    the gradation's own); nmps_mm: the Bailey NMPS. Properties the gradation does not
    allow are None, with the reason in `notes`.
    """
    sizes, passing = (_gradation_arrays(size_mm, name) if percent_passing is None
                      else (_sizes(size_mm, "size_mm"), _numbers(percent_passing, "percent_passing")))
    return GradationResult(_mixtool.gradation(str(name), sizes, passing, nmas_mm, nmps_mm, pbe_pct, pb_pct, gb))


def blend(stockpiles, proportions=None, *, target=None, target_weights=None, band_nmas_mm=None, bounds=None,
          nmas_mm=None):
    """Combined gradation of stockpiles: check given proportions, or optimise them
    towards a target gradation or the M 323 band (constrained least squares).

    stockpiles: a mapping name -> gradation (a (sizes, passing) pair, a mapping with
    size_mm/sieve_mm and percent_passing, or a GradationResult), or a list of
    GradationResults. proportions: % per stockpile (sequence or mapping). target: a
    gradation; target_weights: per target sieve. band_nmas_mm: optimise towards that
    NMAS's control-point band. bounds: name -> (low %, high %). nmas_mm: NMAS of the
    control-point check (default: the blend's own).
    """
    if isinstance(stockpiles, Mapping):
        items = [(str(k), *_gradation_arrays(v, f"stockpile '{k}'")) for k, v in stockpiles.items()]
    else:
        items = [(g.name, *_gradation_arrays(g, "stockpile")) for g in stockpiles]
    names = [i[0] for i in items]
    if isinstance(proportions, Mapping):
        missing = [n for n in names if n not in proportions]
        if missing:
            raise InputError(f"proportions: no value for stockpile(s) {', '.join(missing)}")
        proportions = [proportions[n] for n in names]
    props = None if proportions is None else _numbers(proportions, "proportions")
    tgt = None if target is None else ("target", *_gradation_arrays(target, "target"))
    weights = [] if target_weights is None else _numbers(target_weights, "target_weights")
    pairs = []
    if bounds is not None:
        unknown = [k for k in bounds if k not in names]
        if unknown:
            raise InputError(f"bounds: no stockpile {', '.join(map(repr, unknown))} (stockpiles: {', '.join(names)})")
        pairs = [tuple(float(b) for b in bounds.get(n, (0.0, 100.0))) for n in names]
    return BlendResult(_mixtool.blend(items, tgt, weights, band_nmas_mm, pairs, props, nmas_mm))


# ---- compaction ---------------------------------------------------------------------

def compaction(gyrations, height_mm=None, percent_gmm=None, *, id="specimen", mass_g=None, diameter_mm=150.0,
               gmb_final=None, gmm=None, criteria="aashto", traffic_esals_million=None, ndesign=None,
               ninitial=None, nmax=None, tolerance=1.0, models="all", targets=(95.0,), locking="pine",
               height_resolution_mm=0.0, locking_rate_mm=0.05):
    """Analysis of one gyratory specimen, as `mixtool compaction` makes for each.

    From heights (with gmm and mass_g and/or gmb_final) or from %Gmm values: %Gmm(N),
    the Superpave criteria (criteria 'aashto', 'nchrp-9-9' or 'prowell-brown'; the row
    for traffic_esals_million; levels overridable), the locking point (locking 'pine',
    'three', 'two', 'rate'), CDI/CEI/TDI, the curve models (models 'all' or a list of
    'eq44', 'loglinear', 'kww', 'invlog') and the gyrations to each target %Gmm.
    """
    n = _numbers(gyrations, "gyrations")
    h = [] if height_mm is None else _numbers(height_mm, "height_mm")
    p = [] if percent_gmm is None else _numbers(percent_gmm, "percent_gmm")
    if isinstance(models, str):
        models = compaction_models() if models == "all" else [m.strip() for m in models.split(",")]
    targets = _numbers(np.atleast_1d(targets), "targets")
    return CompactionResult(_mixtool.compaction(
        str(id), n, h, p, mass_g, float(diameter_mm), gmb_final, gmm, criteria, traffic_esals_million, ndesign,
        ninitial, nmax, float(tolerance), list(models), targets, locking, float(height_resolution_mm),
        float(locking_rate_mm)))


def compaction_model(model, params, n):
    """%Gmm of a compaction model ('eq44', 'loglinear', 'kww', 'invlog') at gyrations n."""
    scalar = np.ndim(n) == 0
    out = np.array(_mixtool.compaction_model(model, _numbers(params, "params"), _numbers(np.atleast_1d(n), "n")))
    return float(out[0]) if scalar else out


def compaction_models():
    """The compaction-curve model names."""
    return _mixtool.compaction_models()


# ---- master curves --------------------------------------------------------------------

def fit_master_curve(temperature_C, x, modulus, *, model="sigmoid", shift="polynomial", tref_C=None,
                     creep_time_s=60.0, unit="GPa", label="data"):
    """Fit a master curve and its shift factors at once.

    x: loading frequency in Hz (|E*| models 'sigmoid', 'richards') or loading time in s
    (creep models 'power', 'polynomial', 'cam'); modulus in `unit`. shift: 'free',
    'polynomial', 'wlf', 'arrhenius', 'kaelble'. tref_C is required with several test
    temperatures. Returns a MasterCurveFit (curve, parameters, shift_factors, points,
    n, k, ssr, se_log10, sy_log10, se_sy, r_squared, notes) with .predict(T, x).
    """
    t = _numbers(temperature_C, "temperature_C")
    if tref_C is None:
        temps = sorted(set(t))
        if len(temps) != 1:
            raise InputError(f"{label}: tref_C is required: the data have {len(temps)} test temperatures")
        tref_C = temps[0]
    return MasterCurveFit(_mixtool.fit_master_curve(t, _numbers(x, "x"), _numbers(modulus, "modulus"), model, shift,
                                                    float(tref_C), float(creep_time_s), str(unit), str(label)))


def predict(curve, temperature_C, x):
    """|E*| at (T, f) or S at (T, t) from a fitted master curve, with its standard error
    (log10) and 95 % confidence interval; the m-value for creep curves.

    curve: a MasterCurveFit, its to_dict(), or its `curve` dict. temperature_C and x
    broadcast against each other; scalars give scalar attributes.
    """
    if isinstance(curve, MasterCurveFit):
        c = curve.to_dict()["curve"]
    elif isinstance(curve, Mapping):
        c = dict(curve["curve"] if "curve" in curve else curve)
    else:
        raise InputError("predict: curve must be a MasterCurveFit or a dict from its to_dict()")
    scalar = np.ndim(temperature_C) == 0 and np.ndim(x) == 0
    try:
        t, xs = np.broadcast_arrays(np.asarray(temperature_C, dtype=float), np.asarray(x, dtype=float))
    except ValueError as e:
        raise InputError(f"predict: temperature_C and x do not broadcast ({e})") from None
    d = _mixtool.predict_master_curve(c, t.ravel().tolist(), xs.ravel().tolist())
    if scalar:
        d = {k: v[0] for k, v in d.items()}
    return MasterCurvePrediction(d)


from . import dem  # noqa: E402  (the submodule uses the helpers above)
