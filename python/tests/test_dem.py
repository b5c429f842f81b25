"""dem.predict against `mixtool dem predict --format json` on a tiny specimen (the
smallest settings of tests/cli/dem_test.cpp), and the GIL released during the run."""
import json
import threading
import time

import pytest

import mixtool
from conftest import number, read_csv, run_cli, same

MIX = dict(pb_pct=5.7, gsb=2.72, gb=1.03, gmm=2.504)  # Rep. SP5 (Tables 5.9, 5.11)
TINY = dict(gyrations=2, particles=60, replicates=1, threads=1, shape="sphere")


def rep_sp5():
    rows = [r for r in read_csv("sp5_gradations.csv") if r["blend"] == "rep_sp5"]
    return [number(r["sieve_mm"]) for r in rows], [number(r["percent_passing"]) for r in rows]


@pytest.fixture(scope="module")
def tiny():
    return mixtool.dem.predict(rep_sp5(), **MIX, **TINY)


def test_dem_predict_matches_cli(tiny):
    j = run_cli("dem", "predict", "--gradation", "datasets/sp5_gradations.csv", "--blend", "rep_sp5", "--pb", "5.7",
                "--gsb", "2.72", "--gb", "1.03", "--gmm", "2.504", "--gyrations", "2", "--particles", "60",
                "--replicates", "1", "--threads", "1", "--shape", "sphere")
    d = tiny.to_dict()
    same([{"gyration": g, "percent_gmm_mean": m, "percent_gmm_sd": s, "percent_gmm_min": lo, "percent_gmm_max": hi,
           "height_mm": h, "pressure_kPa": p}
          for g, m, s, lo, hi, h, p in zip(d["gyration"], d["percent_gmm_mean"], d["percent_gmm_sd"],
                                           d["percent_gmm_min"], d["percent_gmm_max"], d["height_mm"],
                                           d["pressure_kPa"])], j["curve"], path="curve")
    same(d["initial_percent_gmm"], j["initial_percent_gmm"], path="initial")
    same(d["loose_percent_gmm"], j["loose_percent_gmm"], path="loose")
    run = d["runs"][0]
    for k in ("particles", "spheres", "diameter_mm", "d_max_mm", "coating_mm", "dt_s", "rayleigh_time_s",
              "inertial_number", "viscous_number", "mean_overlap_ratio", "steps"):
        same(run[k], j["diagnostics"][k], path=k)
    for k in ("fam_scale", "friction", "stiffness_reduction", "seed", "replicates"):
        same(d["settings"][k], j["diagnostics"][k], path=k)
    assert list(tiny.gyration) == [1, 2]
    assert 50 < tiny.percent_gmm_mean[0] < 100


def test_dem_bad_inputs_raise_with_the_library_message():
    with pytest.raises(mixtool.InputError) as e:
        mixtool.dem.predict(rep_sp5(), **{**MIX, "gmm": 9.0}, **TINY)
    stderr, code = run_cli("dem", "predict", "--gradation", "datasets/sp5_gradations.csv", "--blend", "rep_sp5",
                           "--pb", "5.7", "--gsb", "2.72", "--gb", "1.03", "--gmm", "9.0", ok=False)
    # the library names the field (gmm), the CLI its flag (--gmm): otherwise the same message
    assert str(e.value).startswith("gmm 9")
    assert "--" + str(e.value) in stderr and code == 2
    with pytest.raises(mixtool.InputError, match="particles 0: use at least 20"):
        mixtool.dem.predict(rep_sp5(), **MIX, **{**TINY, "particles": 0})
    with pytest.raises(mixtool.InputError, match="shape"):
        mixtool.dem.predict(rep_sp5(), **MIX, **{**TINY, "shape": "cube"})


def test_dem_run_releases_the_gil():
    """A thread counting while dem.predict runs in this one keeps counting."""
    count = [0]
    stop = threading.Event()
    during = {}

    def counter():
        while not stop.is_set():
            count[0] += 1
            time.sleep(0.001)

    def phase(fraction, name):  # the progress callback takes the GIL back briefly
        during.setdefault("calls", 0)
        during["calls"] += 1

    t = threading.Thread(target=counter)
    t.start()
    try:
        time.sleep(0.05)
        before, t0 = count[0], time.perf_counter()
        r = mixtool.dem.predict(rep_sp5(), **MIX, **TINY, progress=phase)
        after, elapsed = count[0], time.perf_counter() - t0
    finally:
        stop.set()
        t.join()
    # holding the GIL for the whole run would leave the counter where it was (give or
    # take the switch interval at the start); released, it counts about once a ms
    assert elapsed > 0.05, elapsed
    assert after - before >= max(5, 0.2 * elapsed / 0.001 / 10), (after - before, elapsed)
    assert during.get("calls", 0) > 0
    assert len(r.gyration) == 2


def test_dem_to_dict_round_trips(tiny):
    d = json.loads(json.dumps(tiny.to_dict(), allow_nan=False))
    assert mixtool.DemResult.from_dict(d) == tiny
    assert isinstance(tiny.runs[0], mixtool.DemRun) and len(tiny.runs[0].percent_gmm) == 2


def test_dem_progress_callback_error_is_raised_after_the_run():
    def fail(fraction, phase):
        raise RuntimeError(f"stopped at {phase}")

    with pytest.raises(RuntimeError, match="stopped at"):
        mixtool.dem.predict(rep_sp5(), **MIX, **TINY, progress=fail)
