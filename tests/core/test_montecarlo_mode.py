"""MAESTRO mode 4 as the ``montecarlo`` mode plugin on the translunar case
(cases/maestro/rae_b_montecarlo.yaml): located errors of its section; the injection
samples' mean and covariance against the input; the same statistics for the same seed in
this process, in a local pool of two workers and on a local Dask cluster; a stop request
keeps the samples simulated (in the result and the streamed CSV); BELL's linear
second-midcourse expectation against the samples' re-targeted second corrections with
small first-midcourse errors; the CLI's printed statistics and CSV of samples. Studies of
tens of samples (the benchmark has 1000)."""

import csv
import math
import os
from pathlib import Path

import numpy as np
import pytest

from workbench import cli, montecarlo as mcs
from workbench.case import loads_case
from workbench.errors import CaseError
from workbench.runners import run

CASE = Path(__file__).resolve().parents[2] / "cases" / "maestro" / "rae_b_montecarlo.yaml"
TEXT = CASE.read_text()
HEAD, SECTION = TEXT.split("\nmontecarlo:\n")


def _text(**keys) -> str:
    """The case with its montecarlo keys replaced or added (YAML flow values)."""
    lines = [ln for ln in SECTION.splitlines() if ln.strip()]
    out = {ln.split(":")[0].strip(): ln for ln in lines}
    for k, v in keys.items():
        if v is None:
            out.pop(k, None)
        else:
            out[k] = f"  {k}: {v}"
    return HEAD + "\nmontecarlo:\n" + "\n".join(out.values()) + "\n"


def _run(**keys):
    return run(loads_case(_text(**keys), str(CASE)))


def _line(text, key):
    return next(i for i, ln in enumerate(text.splitlines(), 1) if ln.startswith(f"  {key}:"))


@pytest.mark.parametrize("keys, key, message", [
    ({"kmonte": 0}, "kmonte", "expected 1 (retro and trim), 2 or -2"),
    ({"second_time": None}, "kmonte", "two midcourses (kmonte 3 or -3) need second_time"),
    ({"covariance": "[1, 2, 3]"}, "covariance", "give the covariance or sigma_position"),
    ({"sigma_velocity": None}, "sigma_position", "give both sigma_position and sigma_velocity"),
    ({"executor": "somewhere"}, "executor", "expected processes (the local pool) or a Dask scheduler"),
    ({"frame": "ecliptic"}, "frame", "local-tangent-plane"),
])
def test_the_section_errors_are_located(keys, key, message):
    text = _text(**keys)
    with pytest.raises(CaseError) as exc:
        loads_case(text, "m.yaml")
    assert str(exc.value).startswith(f"m.yaml:{_line(text, key)}: montecarlo.{key}: ")
    assert message in str(exc.value)


def test_bad_covariance_terms():
    text = _text(sigma_position=None, sigma_velocity=None, covariance="[1, 2, 3]")
    with pytest.raises(CaseError, match=r"montecarlo.covariance: expected the 21 upper-triangle terms"):
        loads_case(text, "m.yaml")
    neg = "[" + ", ".join(["-1"] + ["0"] * 20) + "]"
    with pytest.raises(CaseError, match="not positive semi-definite"):
        loads_case(_text(sigma_position=None, sigma_velocity=None, covariance=neg), "m.yaml")


def test_injection_samples_converge_to_the_input():
    """The draws of the case's local-tangent-plane sigmas, rotated by COVERT, against the
    covariance they are drawn from (5 standard errors of each estimator), and the
    execution-error draws against N(0, 1) and U(-1/2, 1/2)."""
    from wb_builtin.maestro.montecarlo import covariance_of

    case = loads_case(TEXT, str(CASE))
    r, v = np.array([3282066.4497479647, 5175701.75065066, 2752514.8836058355]), \
        np.array([-8421.160338567468, 960.1019788340975, 6737.909211863851])
    cov = covariance_of(case.sections["montecarlo"], r, v)
    ltp = np.diag(np.r_[[1e3, 3e3, 3e3], [1.0, 0.5, 0.5]] ** 2)  # the case's sigmas
    assert np.trace(cov) == pytest.approx(np.trace(ltp), rel=1e-12)
    n = 20_000
    tasks = mcs.draw(cov, n, 17)
    x = np.array([t.state_error for t in tasks])
    assert np.all(np.abs(x.mean(axis=0)) < 5 * np.sqrt(np.diag(cov) / n))
    se = np.sqrt((np.outer(np.diag(cov), np.diag(cov)) + cov * cov) / n)
    assert np.all(np.abs(np.cov(x, rowvar=False) - cov) < 5 * se)
    z = np.array([t.normals for t in tasks]).reshape(-1, 3)
    assert np.all(np.abs(z.mean(axis=0)) < 5 / math.sqrt(len(z)))
    assert np.allclose(np.cov(z, rowvar=False), np.eye(3), atol=5 * math.sqrt(2 / len(z)))
    u = np.array([t.uniforms for t in tasks]).ravel()
    assert u.min() >= -0.5 and u.max() < 0.5 and abs(u.var() - 1 / 12) < 5 * math.sqrt(1 / 180 / len(u))
    again = mcs.draw(cov, 5, 17)
    assert all(np.array_equal(a.state_error, b.state_error) for a, b in zip(again, mcs.draw(cov, 5, 17)))
    assert not np.array_equal(again[0].state_error, mcs.draw(cov, 5, 18)[0].state_error)


def _stats(res):
    b = res.block
    return {k: (v["mean"], v["std"], tuple(v["percentiles"].values())) for k, v in b["items"].items()}, \
        {k: v["successes"] for k, v in b["probabilities"].items()}


@pytest.fixture(scope="module")
def inline():
    return _run(samples=12, workers=1)


def test_the_study_completes(inline):
    res = inline
    assert res.status == "completed", res.message
    b = res.block
    assert b["simulated"] == 12 and b["failed"] == 0
    # every sample re-targeted at 12 h reaches the lunar periapsis within the B-plane
    # tolerances' reach (1 km in B.T and B.R; the second correction's execution errors move it)
    ca = np.array([r["closest_approach"] for r in res.samples])
    assert np.all(np.abs(ca - 2.838e6) < 20e3)
    assert all(r["converged1"] and r["converged2"] for r in res.samples)
    for col in ("dv1", "dv2", "midcourse_fuel", "trim_fuel", "correction_fuel", "attitude_fuel"):
        st = b["items"][col]
        assert st["n"] == 12 and st["min"] <= st["percentiles"]["50"] <= st["max"]
        assert sum(st["histogram"]["counts"]) == 12
    p = b["probabilities"]["within_fuel"]
    assert p["successes"] == sum(r["correction_fuel"] <= 23.0 and r["captured"] for r in res.samples)
    assert p["interval"][0] <= p["p"] <= p["interval"][1]
    # the midcourse fuel is the rocket equation of the executed burns from the start mass
    r0 = res.samples[0]
    assert r0["midcourse_fuel"] == pytest.approx(331.4 * -math.expm1(-r0["midcourse_dv"] / (9.80665 * 226.0)),
                                                 rel=1e-12)


def test_the_same_statistics_in_a_pool(inline):
    pool = _run(samples=12, workers=2, chunk=2)
    assert pool.status == "completed", pool.message
    assert os.getpid() not in {r["pid"] for r in pool.samples}
    assert _stats(pool) == _stats(inline)


def test_the_same_statistics_on_a_dask_cluster(inline, dask_cluster):
    res = _run(samples=12, executor=dask_cluster, chunk=3)
    assert res.status == "completed", res.message
    assert os.getpid() not in {r["pid"] for r in res.samples}  # the cluster's worker processes
    assert _stats(res) == _stats(inline)


def test_scheduler_option_sends_the_samples_to_the_cluster(dask_cluster):
    from workbench.batch import on_scheduler

    case = on_scheduler(loads_case(TEXT, str(CASE)), dask_cluster)
    assert case.sections["montecarlo"]["executor"] == dask_cluster


def test_a_stop_request_keeps_the_samples(tmp_path):
    path = tmp_path / "samples.csv"
    seen = []
    case = loads_case(_text(samples=20, workers=1, chunk=2, samples_file=str(path)), str(CASE))
    res = run(case, observer=seen.append, should_stop=lambda: len(seen) >= 2)
    assert res.status == "cancelled"
    kept = res.block["simulated"]
    assert 4 <= kept < 20 and "kept" in res.message
    rows = list(csv.DictReader(path.open()))
    assert sorted(int(r["index"]) for r in rows) == list(range(kept))  # in the order they finished
    row = next(r for r in rows if r["index"] == "1")
    assert float(row["dv1"]) == pytest.approx(res.samples[1]["dv1"], rel=1e-15)


def test_bell_against_the_samples():
    """Small errors of the anchor's first midcourse (kmonte -3: flown as computed on the anchor,
    no injection error), the second correction re-targeted per sample to 10 m in B.T and B.R:
    each sample's DV2 against BELL's linear map of its own first-burn error, and the samples'
    rms against BELL's expectation sqrt(trace M C1 M^T)."""
    text = _text(kmonte=-3, samples=16, workers=1, sigma_position="[0 m, 0 m, 0 m]",
                 sigma_velocity="[0 m/s, 0 m/s, 0 m/s]", sigma_magnitude=0.002, sigma_pointing="0.1 deg")
    text = text.replace("tol_b_t: 1 km", "tol_b_t: 0.01 km").replace("tol_b_r: 1 km", "tol_b_r: 0.01 km")
    res = run(loads_case(text, str(CASE)))
    assert res.status == "completed", res.message
    bell = res.block["bell"]
    m = np.array(bell["map"])
    worst = 0.0
    for r in res.samples:
        d1 = np.array([r["d_dv1_x"], r["d_dv1_y"], r["d_dv1_z"]])
        dv2 = np.array([r["dv2_x"], r["dv2_y"], r["dv2_z"]])
        worst = max(worst, float(np.linalg.norm(dv2 - m @ d1) / np.linalg.norm(dv2)))
    # measured: within 0.018 % of |DV2| (0.02-0.3 m/s) on every sample; the samples' rms
    # 0.1490 m/s against BELL's 0.1439 m/s (+3.5 %, within the sampling error below)
    assert worst < 0.002
    rms = math.sqrt(np.mean([r["dv2"] ** 2 for r in res.samples]))
    # 16 samples: the mean square's sampling error is at most sqrt(2 / 16) = 35 % (1-sigma)
    assert abs(rms**2 / bell["expected_second_dv"] ** 2 - 1) < 3 * math.sqrt(2 / 16)
    assert bell["expected_second_dv_at_level"] == pytest.approx(1.959964 * bell["expected_second_dv"], rel=1e-6)


@pytest.mark.parametrize("kmonte", [1, -2])
def test_the_other_event_sets(kmonte):
    res = _run(kmonte=kmonte, samples=4, workers=1)
    assert res.status == "completed", res.message
    b = res.block
    if kmonte == 1:
        assert "dv1" not in b["items"] and b["bell"] is None
        assert all(r["midcourse_fuel"] == 0.0 for r in res.samples)
    else:  # the anchor's correction, flown by every sample as computed
        assert {round(r["dv1"], 9) for r in res.samples} == {round(b["anchor"]["first"]["dv_size"], 9)}
        assert "dv2" not in b["items"] and "expected_second_dv" in b["bell"]


def test_the_cli_prints_the_statistics_and_writes_the_samples(tmp_path, capsys):
    case = tmp_path / "mc.yaml"
    case.write_text(_text(samples=6, workers=1))
    code = cli.main(["run", str(case), "--json", str(tmp_path / "r.json"), "--csv", str(tmp_path / "s.csv"),
                     "--plots", str(tmp_path / "plots")])
    out = capsys.readouterr().out
    assert code == 0
    assert "histogram of the correction fuel [kg]" in out and "P(captured, correction fuel <= 23 kg" in out
    assert "BELL: expected second midcourse" in out
    rows = list(csv.DictReader((tmp_path / "s.csv").open()))
    assert len(rows) == 6 and rows[0]["status"] == "ok"
    import json

    data = json.loads((tmp_path / "r.json").read_text())
    assert data["mode"] == "montecarlo" and len(data["montecarlo"]["samples_list"]) == 6
    assert (tmp_path / "plots" / "mc-histogram-correction_fuel.png").stat().st_size > 0
    # the histograms travel in the JSON as the mode's own figures: ``workbench plot`` draws them
    figures = {f["name"]: f for f in data["plots"]["figures"]}
    assert sum(figures["histogram-correction_fuel"]["series"][0]["y"][:-1]) == 6
    assert cli.main(["plot", str(tmp_path / "r.json"), "-o", str(tmp_path / "again")]) == 0
    assert (tmp_path / "again" / "r-histogram-correction_fuel.png").stat().st_size > 0


def test_an_interrupted_cli_run_keeps_its_samples(tmp_path):
    """SIGINT to ``workbench run``: the samples simulated are in the JSON and the streamed CSV,
    the exit status is 130."""
    import json
    import signal
    import subprocess
    import sys
    import time

    case = tmp_path / "mc.yaml"
    stream = tmp_path / "stream.csv"
    case.write_text(_text(samples=5000, workers=1, chunk=2, samples_file=str(stream)))
    proc = subprocess.Popen([sys.executable, "-m", "workbench", "run", str(case), "--json", str(tmp_path / "r.json")],
                            stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    try:
        deadline = time.monotonic() + 120
        while time.monotonic() < deadline and (not stream.exists() or len(stream.read_text().splitlines()) < 5):
            time.sleep(0.1)
        proc.send_signal(signal.SIGINT)
        assert proc.wait(timeout=120) == 130
    finally:
        if proc.poll() is None:
            proc.kill()
    data = json.loads((tmp_path / "r.json").read_text())
    assert data["status"] == "cancelled"
    kept = data["montecarlo"]["simulated"]
    rows = list(csv.DictReader(stream.open()))
    assert 4 <= kept < 5000 and len(rows) == kept == len(data["montecarlo"]["samples_list"])
