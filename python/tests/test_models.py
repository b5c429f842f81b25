"""compaction and the master curve against `mixtool compaction|mastercurve --format
json` on the same shipped datasets."""
import json

import numpy as np
import pytest

import mixtool
from conftest import number, read_csv, run_cli, same

GMB = {"Rep. SP5-1": 2.391, "Rep. SP5-2": 2.380}  # Table 5.11 (datasets/volumetrics_rep_sp5.csv)


def specimens(dataset):
    out = {}
    for r in read_csv(dataset):
        s = out.setdefault(r["specimen"], {"N": [], "h": [], "p": []})
        s["N"].append(number(r["gyration"]))
        s["h"].append(number(r["height_mm"]))
        s["p"].append(number(r["percent_gmm"]))
    return out


def compare_specimen(r, js):
    d = r.to_dict()
    assert d["id"] == js["id"] and d["basis"] == js["basis"]
    same(d["correction_factor"], js["correction_factor"], path="correction_factor")
    same([{"N": n, "height_mm": h, "gmb": g, "percent_gmm": p}
          for n, h, g, p in zip(d["N"], d["height_mm"] or [None] * len(d["N"]), d["gmb"] or [None] * len(d["N"]),
                                d["percent_gmm"])], js["points"], path="points")
    same([{("pass" if k == "passed" else k): x for k, x in c.items()} for c in d["checks"]], js["checks"],
         path="checks")
    same(d["locking_point"], js["locking_point"], path="locking_point")
    assert [m["model"] for m in d["models"]] == [m["model"] for m in js["models"]]
    for m, jm in zip(d["models"], js["models"]):
        same({k: m[k] for k in jm}, jm, rel=1e-12, path=f"models.{jm['model']}")
    same(d["indices"], js["indices"], path="indices")
    same(d["predictions"], js["predictions"], path="predictions")


def test_compaction_from_heights_matches_cli():
    j = run_cli("compaction", "datasets/compaction_rep_sp5.csv", "--gmm", "2.504", "--gmb-final",
                ",".join(f"{k}={v}" for k, v in GMB.items()), "--traffic-esals", "10", "--target", "95,96",
                "--no-figure")
    spec = specimens("compaction_rep_sp5.csv")
    assert [s["id"] for s in j["specimens"]] == list(spec)
    for js in j["specimens"]:
        s = spec[js["id"]]
        r = mixtool.compaction(s["N"], height_mm=s["h"], id=js["id"], gmm=2.504, gmb_final=GMB[js["id"]],
                               traffic_esals_million=10, targets=[95, 96])
        compare_specimen(r, js)
        assert r.criteria.ndesign == j["criteria"]["ndesign"]
        best = r.best_model
        assert best is not None and best.predict(50.0) == pytest.approx(
            float(mixtool.compaction_model(best.model, [p.estimate for p in best.parameters], [50.0])[0]))


def test_compaction_from_percent_gmm_matches_cli():
    j = run_cli("compaction", "datasets/compaction_loose_mixes.csv", "--use-percent-gmm", "--criteria", "nchrp-9-9",
                "--model", "eq44,loglinear", "--no-figure")
    spec = specimens("compaction_loose_mixes.csv")
    for js in j["specimens"]:
        s = spec[js["id"]]
        r = mixtool.compaction(np.array(s["N"]), percent_gmm=np.array(s["p"]), id=js["id"], criteria="nchrp-9-9",
                               models=["eq44", "loglinear"])
        compare_specimen(r, js)


def test_compaction_bad_inputs_raise():
    with pytest.raises(mixtool.InputError) as e:
        mixtool.compaction([1, 2, 3], percent_gmm=[85.0, 84.0, 86.0], id="S1")
    assert "S1" in str(e.value)
    with pytest.raises(mixtool.InputError, match="criteria|aashto"):
        mixtool.compaction([1, 2, 3], percent_gmm=[85.0, 86.0, 87.0], criteria="superpave9")
    with pytest.raises(mixtool.NumericalError):
        mixtool.compaction([1, 2, 3], percent_gmm=[85.0, 85.0, 85.0])


def estar(mix):
    rows = [r for r in read_csv("estar_diametral.csv") if r["mix"] == mix]
    return ([number(r["temperature_C"]) for r in rows], [number(r["frequency_Hz"]) for r in rows],
            [number(r["estar_GPa"]) for r in rows])


@pytest.mark.parametrize("shift", ["polynomial", "wlf", "free"])
def test_master_curve_matches_cli(shift):
    at = [(6.0, 10.0), (-12.0, 25.0), (24.0, 0.5)] + ([] if shift == "free" else [(15.0, 3.0)])
    j = run_cli("mastercurve", "datasets/estar_diametral.csv", "--tref", "6", "--mix", "B34", "--shift", shift,
                *[a for T, f in at for a in ("--predict", f"{T:g},{f:g}")])
    (jc,) = j["curves"]
    t, f, e = estar("B34")
    fit = mixtool.fit_master_curve(t, f, e, shift=shift, tref_C=6, label="B34")
    d = fit.to_dict()
    for k in ("n", "k", "ssr", "se_log10", "sy_log10", "se_sy", "r_squared", "notes", "parameters"):
        same(d[k], jc[k], path=k)
    same(d["shift_factors"], jc["shift_factors"], path="shift_factors")
    same([{"temperature_C": p["temperature_C"], "frequency_Hz": p["x"], "log10_aT": p["log10_aT"],
           "reduced_frequency_Hz": p["reduced_x"], "measured": p["measured"], "fitted": p["fitted"],
           "residual_log10": p["residual_log10"]} for p in d["points"]], jc["points"], path="points")
    same(d["curve"]["covariance"], jc["covariance"], path="covariance")
    p = mixtool.predict(fit, [T for T, _ in at], [x for _, x in at])
    pd = p.to_dict()
    same([{"temperature_C": pd["temperature_C"][i], "frequency_Hz": pd["x"][i], "log10_aT": pd["log10_aT"][i],
           "reduced_frequency_Hz": pd["reduced_x"][i], "modulus": pd["modulus"][i], "se_log10": pd["se_log10"][i],
           "ci95_low": pd["lower"][i], "ci95_high": pd["upper"][i]} for i in range(len(at))],
         [{k: v for k, v in q.items() if k != "mix"} for q in j["predictions"]], path="predictions")
    assert isinstance(p.modulus, np.ndarray) and p.modulus.shape == (len(at),)


def test_master_curve_saved_with_to_dict_predicts_the_same():
    t, f, e = estar("B34")
    fit = mixtool.fit_master_curve(t, f, e, tref_C=6)
    saved = json.loads(json.dumps(fit.to_dict(), allow_nan=False))
    assert mixtool.MasterCurveFit.from_dict(saved) == fit
    a = fit.predict(10.0, 5.0)
    for c in (saved, saved["curve"], mixtool.MasterCurveFit.from_dict(saved)):
        assert mixtool.predict(c, 10.0, 5.0) == a
    assert isinstance(a.modulus, float)
    # broadcasting: one temperature, several frequencies
    grid = mixtool.predict(fit, 10.0, np.array([0.1, 1.0, 10.0]))
    assert grid.modulus.shape == (3,) and np.all(np.diff(grid.modulus) > 0)


def test_master_curve_bad_inputs_raise_with_the_library_message():
    t, f, e = estar("B34")
    e[3] = -1.0
    with pytest.raises(mixtool.InputError) as err:
        mixtool.fit_master_curve(t, f, e, tref_C=6, label="B34")
    assert "B34" in str(err.value)
    with pytest.raises(mixtool.InputError, match="tref_C is required"):
        mixtool.fit_master_curve(*estar("B34"))
    with pytest.raises(mixtool.InputError, match="model|sigmoid"):
        mixtool.fit_master_curve(*estar("B34"), tref_C=6, model="gompertz")
    fit = mixtool.fit_master_curve(*estar("B34"), tref_C=6)
    with pytest.raises(mixtool.InputError):
        mixtool.predict(fit, -300.0, 10.0)


def test_compaction_to_dict_round_trips():
    s = specimens("compaction_rep_sp5.csv")["Rep. SP5-1"]
    r = mixtool.compaction(s["N"], height_mm=s["h"], gmm=2.504, gmb_final=2.391)
    back = mixtool.CompactionResult.from_dict(json.loads(json.dumps(r.to_dict(), allow_nan=False)))
    assert back == r and back.best_model == r.best_model
