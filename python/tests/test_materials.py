"""volumetrics, gradation and blend against `mixtool volumetrics|gradation|blend
--format json` on the same shipped datasets."""
import json

import numpy as np
import pytest

import mixtool
from conftest import number, read_csv, run_cli, same

# the datasets' column -> the library's field (vtm_pct is Va)
FIELDS = {"gmm": "gmm", "gmb": "gmb", "gb": "gb", "pb_pct": "pb_pct", "ps_pct": "ps_pct", "gsb": "gsb",
          "gse": "gse", "pba_pct": "pba_pct", "pbe_pct": "pbe_pct", "vtm_pct": "va_pct", "vma_pct": "vma_pct",
          "vfa_pct": "vfa_pct"}


@pytest.mark.parametrize("dataset", ["volumetrics_sp5.csv", "volumetrics_rep_sp5.csv", "volumetrics_rg3.csv"])
def test_volumetrics_matches_cli(dataset):
    j = run_cli("volumetrics", f"datasets/{dataset}", "--nmas", "12.5", "--traffic", "10", "--skip-invalid")
    rows = read_csv(dataset)
    skipped = {s["name"]: s for s in j["skipped"]}
    assert len(j["specimens"]) + len(skipped) == len(rows)
    specimens = iter(j["specimens"])
    checked = 0
    for row in rows:
        inputs = {f: number(row[c]) for c, f in FIELDS.items()}  # NaN: not given
        name = row["specimen"] or row["source"]  # the CLI's name columns, in order
        if name in skipped:  # an impossible row (ERRATA.md): the same message as the CLI's
            with pytest.raises(mixtool.InputError) as e:
                mixtool.volumetrics(name, **inputs)
            assert skipped[name]["message"] in str(e.value)
            continue
        s = next(specimens)
        v = mixtool.volumetrics(name, nmas_mm=12.5, traffic_million_esals=10, **inputs)
        assert v.name == s["name"]
        d = v.to_dict()
        cli_values = {("va_pct" if k == "vtm_pct" else k): x for k, x in s["values"].items()}
        cli_origins = {("va_pct" if k == "vtm_pct" else k): x for k, x in s["origins"].items()}
        same({k: d[k] for k in cli_values}, cli_values, path="values")
        assert {k: d["origins"][k] for k in cli_origins} == cli_origins
        same(d["gse_from_gmm"], s["gse_from_gmm"], path="gse_from_gmm")
        same(d["discrepancies"], s["discrepancies"], path="discrepancies")
        same([{("pass" if k == "passed" else k): x for k, x in c.items()} for c in d["criteria"]], s["criteria"],
             path="criteria")
        checked += bool(v.criteria)
    assert checked  # the VMA / VFA checks ran


def test_volumetrics_bad_input_raises_with_the_library_message():
    with pytest.raises(mixtool.InputError) as e:
        mixtool.volumetrics("S1", gmm=10.0, gmb=2.35)
    assert "S1" in str(e.value) and "gmm" in str(e.value).lower()
    with pytest.raises(mixtool.InputError, match="unknown volumetric field"):
        mixtool.volumetrics("S1", gmmm=2.5)


def gradations_in(dataset, key):
    out = {}
    for r in read_csv(dataset):
        out.setdefault(r[key], ([], []))
        out[r[key]][0].append(number(r["sieve_mm"]))
        out[r[key]][1].append(number(r["percent_passing"]))
    return out


def test_gradation_matches_cli():
    j = run_cli("gradation", "datasets/sp5_gradations.csv", "--pbe", "5.5", "--gb", "1.03", "--pb", "5.7")
    grads = gradations_in("sp5_gradations.csv", "blend")
    assert [g["name"] for g in j["gradations"]] == list(grads)
    for jg in j["gradations"]:
        sizes, passing = grads[jg["name"]]
        g = mixtool.gradation(sizes, passing, jg["name"], pbe_pct=5.5, gb=1.03, pb_pct=5.7)
        d = g.to_dict()
        same(d["size_mm"], jg["sieves_mm"], path="sieves")
        for k in ("percent_passing", "nmas_mm", "maximum_size_mm", "nmps_mm", "control_nmas_mm",
                  "control_points_pass", "bailey", "fineness_modulus", "surface_area_m2_per_kg", "p0075_pct",
                  "film_thickness_um", "notes"):
            same(d[k], jg[k], path=k)
        same([{("pass" if k == "passed" else k): x for k, x in c.items()} for c in d["control_points"]],
             jg["control_points"], path="control_points")
        assert g.passing_at(0.075) == pytest.approx(jg["p0075_pct"], rel=1e-15)
    # sieve names are accepted as well as sizes
    r = read_csv("sp5_gradations.csv")
    by_name = mixtool.gradation([x["sieve"] for x in r if x["blend"] == "rep_sp5"],
                                [number(x["percent_passing"]) for x in r if x["blend"] == "rep_sp5"], "rep_sp5",
                                pbe_pct=5.5, gb=1.03, pb_pct=5.7)
    assert by_name.nmas_mm == j["gradations"][0]["nmas_mm"]


PILES = "datasets/stockpile_gradations.csv"


def blend_compare(b, jb, cli_has_target):
    d = b.to_dict()
    same(d["proportions_pct"], jb["proportions_pct"], path="proportions")
    same(d["size_mm"], jb["sieves_mm"], path="sieves")
    same(d["percent_passing"], jb["combined_pct"], path="combined")
    same([{("pass" if k == "passed" else k): x for k, x in c.items()} for c in d["control_points"]],
         jb["control_points"], path="control_points")
    same(d["control_points_pass"], jb["control_points_pass"], path="control_points_pass")
    if cli_has_target:
        same(d["weighted_sse"], jb["weighted_sse"], path="weighted_sse")


def test_blend_given_proportions_matches_cli():
    props = {r["stockpile"]: number(r["proportion_pct"]) for r in read_csv("rep_sp5_proportions.csv")}
    piles = gradations_in("stockpile_gradations.csv", "stockpile")
    assert list(props) == list(piles)
    j = run_cli("blend", PILES, "--proportions", ",".join(f"{p:g}" for p in props.values()))
    (jb,) = j["blends"]
    b = mixtool.blend(piles, props)
    blend_compare(b, jb, False)
    assert b.proportions == props
    # GradationResults in, same blend out
    grads = [mixtool.gradation(s, p, name) for name, (s, p) in piles.items()]
    assert mixtool.blend(grads, list(props.values())) == b


def test_blend_optimised_towards_a_target_matches_cli():
    piles = gradations_in("stockpile_gradations.csv", "stockpile")
    target = gradations_in("sp5_gradations.csv", "blend")["rep_sp5"]
    j = run_cli("blend", PILES, "--target", "datasets/sp5_gradations.csv", "--target-group", "rep_sp5")
    (jb,) = j["blends"]
    b = mixtool.blend(piles, target=target)
    blend_compare(b, jb, True)
    assert b.iterations == jb["iterations"]
    assert sum(b.proportions_pct) == pytest.approx(100.0, abs=1e-9)


def test_blend_band_with_bounds_matches_cli():
    piles = gradations_in("stockpile_gradations.csv", "stockpile")
    first = next(iter(piles))
    j = run_cli("blend", PILES, "--band", "--nmas", "9.5", "--bounds", f"{first}:5:20")
    (jb,) = j["blends"]
    b = mixtool.blend(piles, band_nmas_mm=9.5, bounds={first: (5, 20)}, nmas_mm=9.5)
    blend_compare(b, jb, True)
    assert 5 - 1e-9 <= b.proportions[first] <= 20 + 1e-9


def test_blend_bad_inputs():
    piles = gradations_in("stockpile_gradations.csv", "stockpile")
    with pytest.raises(mixtool.InputError) as e:
        mixtool.blend(piles, [50, 50, 10, 10])
    stderr, code = run_cli("blend", PILES, "--proportions", "50,50,10,10", ok=False)
    assert str(e.value) in stderr and code == 2
    with pytest.raises(mixtool.InputError, match="bounds: no stockpile"):
        mixtool.blend(piles, band_nmas_mm=12.5, bounds={"nope": (0, 10)})


def test_to_dict_round_trips():
    piles = gradations_in("stockpile_gradations.csv", "stockpile")
    results = [mixtool.volumetrics("S", gmm=2.5, gmb=2.4, gsb=2.7, pb_pct=5.0, gb=1.03),
               mixtool.gradation(*piles["half_inch_ca"], "half_inch_ca"),
               mixtool.blend(piles, band_nmas_mm=9.5)]
    for r in results:
        back = type(r).from_dict(json.loads(json.dumps(r.to_dict(), allow_nan=False)))
        assert back == r
    g = results[1]
    assert isinstance(g.size_mm, np.ndarray) and g.size_mm.dtype == float
