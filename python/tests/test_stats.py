"""anova, tukey and pearson against `mixtool anova|tukey|pearson --format json` on the
same shipped datasets."""
import json

import numpy as np
import pytest

import mixtool
from conftest import number, read_csv, run_cli, same


def groups_of(rows, key):
    return [r[key] for r in rows]


def test_anova_raw_matches_cli():
    rows = read_csv("compaction_rep_sp5.csv")
    j = run_cli("anova", "datasets/compaction_rep_sp5.csv", "--group", "specimen", "--value", "height_mm", "--welch")
    (a,) = j["analyses"]
    r = mixtool.anova([number(x["height_mm"]) for x in rows], groups_of(rows, "specimen"))
    same([g.to_dict() for g in r.groups], a["groups"], path="groups")
    same({"ss": r.ss_between, "df": r.df_between, "ms": r.ms_between, "f": r.f, "p": r.p, "f_crit": r.f_crit},
         a["between"], path="between")
    same({"ss": r.ss_within, "df": r.df_within, "ms": r.ms_within}, a["within"], path="within")
    same({"ss": r.ss_total, "df": r.df_total}, a["total"], path="total")
    same(r.brown_forsythe.to_dict(), a["brown_forsythe"], path="brown_forsythe")
    same(r.welch.to_dict(), a["welch"], path="welch")
    assert r.alpha == a["alpha"]


def summary_rows(stratum):
    rows = [x for x in read_csv("bbr_creep.csv") if x["temperature_C"] == stratum]
    return ([x["mix"] for x in rows], [int(x["n"]) for x in rows], [number(x["stiffness_60s_GPa_mean"]) for x in rows],
            [number(x["stiffness_60s_cv_pct"]) for x in rows])


SUMMARY = ("datasets/bbr_creep.csv", "--summary", "--mean", "stiffness_60s_GPa_mean", "--cv", "stiffness_60s_cv_pct",
           "--n", "n", "--by", "temperature_C")


def test_anova_summary_matches_cli():
    j = run_cli("anova", *SUMMARY, "--welch")
    assert len(j["analyses"]) == len({x["temperature_C"] for x in read_csv("bbr_creep.csv")})
    for a in j["analyses"]:
        names, n, mean, cv = summary_rows(a["strata"]["temperature_C"])
        r = mixtool.anova_summary(names, n, mean, cv_pct=cv)
        same([g.to_dict() for g in r.groups], a["groups"], path="groups")
        same({"ss": r.ss_between, "df": r.df_between, "ms": r.ms_between, "f": r.f, "p": r.p, "f_crit": r.f_crit},
             a["between"], path="between")
        same({"ss": r.ss_within, "df": r.df_within, "ms": r.ms_within}, a["within"], path="within")
        same(r.welch.to_dict(), a["welch"], path="welch")


def pairs_json(r):
    return [{k: p[k] for k in ("a", "b", "diff", "lwr", "upr", "p_adj", "significant", "se", "df")}
            for p in r.to_dict()["pairs"]]


@pytest.mark.parametrize("method", ["tukey", "games-howell"])
def test_tukey_summary_matches_cli(method):
    j = run_cli("tukey", *SUMMARY, "--method", method)
    for a in j["analyses"]:
        names, n, mean, cv = summary_rows(a["strata"]["temperature_C"])
        r = mixtool.tukey_summary(names, n, mean, cv_pct=cv, method=method)
        same(pairs_json(r), a["pairs"], path="pairs")
        assert r.letters == a["letters"]
        assert r.method == method


@pytest.mark.parametrize("method", ["tukey", "games-howell"])
def test_tukey_raw_matches_cli(method):
    rows = read_csv("compaction_loose_mixes.csv")
    j = run_cli("tukey", "datasets/compaction_loose_mixes.csv", "--group", "specimen", "--value", "percent_gmm",
                "--method", method)
    assert j["analyses"]
    for a in j["analyses"]:  # one per stratum (the mix column)
        mine = [x for x in rows if all(x[k] == v for k, v in a["strata"].items())]
        r = mixtool.tukey(np.array([number(x["percent_gmm"]) for x in mine]), groups_of(mine, "specimen"),
                          method=method)
        same(pairs_json(r), a["pairs"], path="pairs")
        assert r.letters == a["letters"]


COLUMNS = ["nmas_mm", "ndesign", "design_binder_content_pct", "gmm", "gmb", "vma_pct", "air_voids_pct"]


@pytest.mark.parametrize("method", ["pearson", "spearman"])
def test_pearson_matches_cli(method):
    rows = read_csv("mixtures.csv")
    j = run_cli("pearson", "datasets/mixtures.csv", "--columns", ",".join(COLUMNS),
                *(["--spearman"] if method == "spearman" else []))
    data = {c: [number(x[c]) for x in rows] for c in COLUMNS}
    r = mixtool.pearson(data, method=method)
    assert r.columns == j["columns"] == COLUMNS
    same(r.to_dict()["r"], j["r"], path="r")
    same(r.to_dict()["p"], j["p"], path="p")
    assert r.to_dict()["n"] == j["n"]
    assert r.r.shape == (len(COLUMNS), len(COLUMNS))
    if method == "pearson":
        assert mixtool.pearson_r(data["gmm"], data["gmb"]) == pytest.approx(r.r[3, 4], rel=1e-14)


def test_inputs_lists_arrays_tuples_and_mappings_agree():
    values = [2.1, 2.3, 1.9, 3.2, 3.4, 3.1, 2.6, 2.8]
    groups = ["x", "x", "x", "y", "y", "y", "z", "z"]
    a = mixtool.anova(values, groups)
    assert mixtool.anova(np.array(values), np.array(groups)) == a
    assert mixtool.anova(tuple(values), tuple(groups)) == a
    assert mixtool.anova({"x": values[:3], "y": values[3:6], "z": values[6:]}) == a
    assert [g.name for g in a.groups] == ["x", "y", "z"]  # first appearance


def test_pandas_columns_if_available():
    pd = pytest.importorskip("pandas")
    df = pd.DataFrame({"v": [2.1, 2.3, 1.9, 3.2, 3.4, 3.1], "g": list("aaabbb")})
    assert mixtool.anova(df.v, df.g) == mixtool.anova(list(df.v), list(df.g))
    assert mixtool.pearson(df[["v"]].assign(w=[1, 2, 3, 4, 5, 7])).columns == ["v", "w"]


def test_bad_inputs_raise_with_the_library_message():
    with pytest.raises(mixtool.InputError, match="same length"):
        mixtool.anova([1.0, 2.0], ["a"])
    with pytest.raises(mixtool.InputError, match="sd_type"):
        mixtool.anova_summary(["a", "b"], [3, 3], [1.0, 2.0], sd=[0.1, 0.2], sd_type="both")
    with pytest.raises(mixtool.InputError, match="method"):
        mixtool.tukey([1.0, 2.0, 3.0, 4.0], list("aabb"), method="scheffe")
    with pytest.raises(mixtool.InputError):
        mixtool.anova([1.0, "x"], ["a", "b"])
    # a constant column has no correlation: a NumericalError naming it
    with pytest.raises(mixtool.NumericalError, match="flat"):
        mixtool.pearson({"flat": [1.0, 1.0, 1.0, 1.0], "other": [1.0, 2.0, 3.0, 5.0]})
    assert issubclass(mixtool.InputError, mixtool.Error) and issubclass(mixtool.InputError, ValueError)
    assert issubclass(mixtool.NumericalError, mixtool.Error) and issubclass(mixtool.IoError, mixtool.Error)


def test_error_messages_equal_the_clis(tmp_path):
    """The CLI prints the library's message after naming the file and column."""
    f = tmp_path / "one_group.csv"
    f.write_text("mix,value\na,1.0\na,2.0\na,3.5\n")
    stderr, code = run_cli("anova", f, "--group", "mix", "--value", "value", ok=False)
    assert code == 2
    with pytest.raises(mixtool.InputError) as e:
        mixtool.anova([1.0, 2.0, 3.5], ["a", "a", "a"])
    assert str(e.value) in stderr
    f.write_text("x,y\n1,3\n1,4\n1,6\n")
    stderr, code = run_cli("pearson", f, ok=False)
    with pytest.raises(mixtool.NumericalError) as e:
        mixtool.pearson({"x": [1.0, 1.0, 1.0], "y": [3.0, 4.0, 6.0]})
    assert str(e.value) in stderr and code == 3


def test_to_dict_round_trips():
    rows = read_csv("compaction_rep_sp5.csv")
    results = [
        mixtool.anova([number(x["height_mm"]) for x in rows], groups_of(rows, "specimen")),
        mixtool.tukey([number(x["height_mm"]) for x in rows], groups_of(rows, "specimen")),
        mixtool.pearson({"a": [1.0, 2.0, 3.0, 4.5], "b": [2.0, 2.5, 3.5, 3.0]}),
    ]
    for r in results:
        d = r.to_dict()
        text = json.dumps(d, allow_nan=False)
        back = type(r).from_dict(json.loads(text))
        assert back == r and back.to_dict() == d
        d["alpha" if "alpha" in d else "method"] = "changed"  # a copy: the result is not modified
        assert r.to_dict() != d
