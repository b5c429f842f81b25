"""Result objects: attribute access over the plain data the extension returns.

Every result keeps the plain data (dicts, lists, str, int, float, None for a missing
or non-finite number, as in ``mixtool --format json``); ``to_dict()`` returns a deep
copy of it, JSON-ready, and ``type(r).from_dict(d)`` rebuilds an equal result.
Attributes present lists of numbers as NumPy arrays (None becomes NaN), nested
dicts as records and lists of dicts as lists of records.
"""
from __future__ import annotations

import copy
import math
from numbers import Integral, Real

import numpy as np


def _is_number(x):
    return x is None or (isinstance(x, Real) and not isinstance(x, bool))


def _as_array(v):
    if any(x is None or (isinstance(x, float) and not math.isfinite(x)) for x in v) or not all(
            isinstance(x, Integral) for x in v):
        return np.array([np.nan if x is None else x for x in v], dtype=float)
    return np.array(v, dtype=np.int64)


class Record:
    """A result with attributes. Subclasses name the records of their children."""

    _children: dict = {}   # key -> Record subclass for a nested dict or a list of dicts
    _plain: tuple = ()     # keys whose dicts stay dicts (name -> value maps)

    def __init__(self, data):
        if not isinstance(data, dict):
            raise TypeError(f"{type(self).__name__} needs a dict, not {type(data).__name__}")
        object.__setattr__(self, "_data", data)

    @classmethod
    def from_dict(cls, data):
        """The result a to_dict() came from."""
        return cls(copy.deepcopy(data))

    def to_dict(self):
        """Plain data (dicts, lists, numbers, str, None): json.dumps() accepts it."""
        return copy.deepcopy(self._data)

    def keys(self):
        return list(self._data.keys())

    def __getattr__(self, name):
        data = object.__getattribute__(self, "_data")
        if name not in data:
            raise AttributeError(f"{type(self).__name__} has no attribute '{name}' (has: {', '.join(data)})")
        return self._wrap(name, data[name])

    def __getitem__(self, name):
        return getattr(self, name)

    def __setattr__(self, name, value):
        raise AttributeError(f"{type(self).__name__} is read-only")

    def __dir__(self):
        return sorted(set(super().__dir__()) | set(self._data))

    def __eq__(self, other):
        return type(self) is type(other) and self._data == other._data

    __hash__ = None

    def _wrap(self, name, v):
        child = self._children.get(name, Record)
        if isinstance(v, dict):
            return dict(v) if name in self._plain else child(v)
        if isinstance(v, list) and v:
            if all(isinstance(x, dict) for x in v):
                return [child(x) for x in v]
            if all(_is_number(x) for x in v):
                return _as_array(v)
            if all(isinstance(x, list) and x and all(_is_number(y) for y in x) for x in v):
                return _as_array([y for x in v for y in x]).reshape(len(v), -1)
        return copy.deepcopy(v) if isinstance(v, (list, dict)) else v

    def _summary(self):
        parts = []
        for k, v in self._data.items():
            if isinstance(v, bool) or v is None or isinstance(v, (str, Integral)):
                parts.append(f"{k}={v!r}")
            elif isinstance(v, float):
                parts.append(f"{k}={v:.6g}")
            if len(parts) == 6:
                break
        return ", ".join(parts)

    def __repr__(self):
        return f"{type(self).__name__}({self._summary()})"


def _g(v, digits=6):
    return "-" if v is None else f"{v:.{digits}g}"


class AnovaResult(Record):
    """One-way ANOVA table (report Tables 5.22-5.43)."""

    def __repr__(self):
        d = self._data
        return (f"AnovaResult(F({d['df_between']:g}, {d['df_within']:g}) = {_g(d['f'])}, p = {_g(d['p'], 4)}, "
                f"groups: {', '.join(g['name'] for g in d['groups'])})")

    def __str__(self):
        d = self._data
        lines = ["Groups      Count  Mean        SD"]
        for g in d["groups"]:
            lines.append(f"{g['name']:<11} {g['n']:>5}  {_g(g['mean']):<11} {_g(g['sd'], 4)}")
        lines.append("Source of Variation  SS            df   MS            F        P-value   F crit")
        lines.append(f"Between Groups       {_g(d['ss_between'], 8):<13} {d['df_between']:<4g} "
                     f"{_g(d['ms_between'], 8):<13} {d['f']:<8.3f} {d['p']:<9.2e} {d['f_crit']:.3f}")
        lines.append(f"Within Groups        {_g(d['ss_within'], 8):<13} {d['df_within']:<4g} {_g(d['ms_within'], 8)}")
        lines.append(f"Total                {_g(d['ss_total'], 8):<13} {d['df_total']:<4g}")
        return "\n".join(line.rstrip() for line in lines)


class PairwiseResult(Record):
    """All-pairs comparisons with the compact letter display."""

    _plain = ("letters",)

    def __str__(self):
        d = self._data
        lines = [f"{'Tukey HSD' if d['method'] == 'tukey' else 'Games-Howell'} (alpha = {d['alpha']})",
                 "Pair                 Diff        Lower       Upper       p adj   Significant"]
        for p in d["pairs"]:
            lines.append(f"{p['a'] + ' - ' + p['b']:<20} {_g(p['diff'], 5):<11} {_g(p['lwr'], 5):<11} "
                         f"{_g(p['upr'], 5):<11} {p['p_adj']:.4f}  {'yes' if p['significant'] else 'no'}")
        lines.append("Group       Mean        Letters")
        for g in sorted(d["groups"], key=lambda g: -g["mean"]):
            lines.append(f"{g['name']:<11} {_g(g['mean']):<11} {d['letters'][g['name']]}")
        return "\n".join(line.rstrip() for line in lines)


class CorrelationResult(Record):
    """Correlation matrix: columns, r, p (two-sided) and n per pair."""


class VolumetricsResult(Record):
    """Volumetric properties of one specimen; `origins` says how each was obtained."""

    _plain = ("origins",)


class GradationResult(Record):
    """Properties of one gradation (sizes in mm, cumulative % passing)."""

    def passing_at(self, size_mm):
        """% passing at any size (log-linear interpolation); None outside the data."""
        from . import _mixtool
        return _mixtool.passing_at(self._data["size_mm"], self._data["percent_passing"], float(size_mm))


class BlendResult(Record):
    """Combined gradation of a blend and its proportions."""

    @property
    def proportions(self):
        """Stockpile name -> proportion, %."""
        return dict(zip(self._data["stockpiles"], self._data["proportions_pct"]))


class CompactionModelFit(Record):
    """One fitted compaction-curve model."""

    def predict(self, n):
        """%Gmm of the fitted model at gyrations n (scalar or sequence)."""
        from . import _mixtool
        if not self._data["ok"]:
            raise ValueError(f"model {self._data['model']} did not fit: {self._data['message']}")
        params = [p["estimate"] for p in self._data["parameters"]]
        scalar = np.ndim(n) == 0
        out = np.array(_mixtool.compaction_model(self._data["model"], params, np.atleast_1d(n).astype(float).tolist()))
        return float(out[0]) if scalar else out


class CompactionResult(Record):
    """Analysis of one gyratory specimen: %Gmm(N), criteria, locking point, indices, models."""

    _children = {"models": CompactionModelFit}

    @property
    def best_model(self):
        """The fitted model with the smallest AIC (an exact fit first), or None."""
        ok = [m for m in self.models if m.ok]
        if not ok:
            return None
        return min(ok, key=lambda m: -math.inf if m.aic is None else m.aic)


class MasterCurvePrediction(Record):
    """Master-curve predictions at (temperature, frequency or time) points."""


class MasterCurveFit(Record):
    """A fitted master curve; `curve` is what predict() needs (save it with to_dict())."""

    _plain = ("curve",)

    def predict(self, temperature_C, x):
        """|E*| at (T, f) or S at (T, t), with its standard error and 95 % interval."""
        from . import predict
        return predict(self, temperature_C, x)


class DemRun(Record):
    """One simulated specimen."""


class DemResult(Record):
    """A DEM-predicted gyratory compaction curve over replicate specimens."""

    _children = {"runs": DemRun, "mould_runs": DemRun}
