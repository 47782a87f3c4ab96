"""foldwing_rs.studies: designs, bad input, failing samples, the local and
the Dask executors (a LocalCluster of 2 worker processes, one killed
mid-study), resuming from the results file, statistics, Sobol indices and
plots. A consistency test (the executors and the resume against one local
run), not a validation: every sample is the duke case on a cheap lattice
(2Δx, 8×8 plates, 6 component and 4 system modes, speeds 8–16 m/s), where
it flutters near 10.5 m/s."""

import json
import logging
import os
import signal

import numpy as np
import pandas as pd
import pytest

import foldwing_rs as fw
from cheap_duke import CHEAP_DUKE

st = pytest.importorskip("foldwing_rs.studies")
distributed = pytest.importorskip("distributed")

CHEAP = {**CHEAP_DUKE, "modes.system_modes": 4}
SPEEDS = [8.0, 10.0, 12.0, 14.0, 16.0]
PARAMS = [
    st.Uniform("B.span", 0.16, 0.20),
    st.Normal("flow.density", 1.20, 0.03),
    st.TruncatedNormal("modes.damping_ratio", 0.005, 0.01, 0.0, 0.03),
    st.Uniform(("A.le_sweep", "B.le_sweep"), 36.0, 41.0, name="le_sweep_AB"),
]


def study(design=None):
    design = st.latin_hypercube(PARAMS, 40, seed=7) if design is None else design
    return st.Study(fw.Case.duke(), design, overrides=CHEAP, speeds=SPEEDS)


@pytest.fixture(scope="module")
def local():
    s = study()
    df = s.run("threads", max_workers=2)
    assert s.executed == 40
    return df


@pytest.fixture(scope="module")
def cluster():
    with distributed.LocalCluster(
        n_workers=2,
        threads_per_worker=1,
        processes=True,
        dashboard_address=None,
        silence_logs=logging.CRITICAL,
    ) as c, distributed.Client(c) as client:
        yield client


def test_local_study_rows(local):
    assert list(local.index) == list(range(40))
    assert list(local.columns[:4]) == [p.label for p in PARAMS]
    assert set(st.RESULT_COLUMNS) <= set(local.columns)
    assert (local["kind"] == "flutter").all(), local["kind"].value_counts()
    assert local["critical_speed"].between(8.0, 16.0).all()
    # The inputs reach the case: the critical speed varies across samples
    # and a tied parameter sets both keys.
    assert local["critical_speed"].std() > 0.01
    s = study()
    ov = s.sample_overrides(3)
    assert ov["A.le_sweep"] == ov["B.le_sweep"] == local.loc[3, "le_sweep_AB"]
    one = st.run_sample(s.case_toml, ov, SPEEDS)
    assert one["critical_speed"] == local.loc[3, "critical_speed"]


def test_dask_cluster_gives_the_local_results(local, cluster):
    s = study()
    df = s.run(cluster)
    assert s.executed == 40
    pd.testing.assert_frame_equal(df, local)


def test_a_killed_worker_loses_and_duplicates_no_sample(local, cluster, tmp_path):
    pids = cluster.run(os.getpid)
    victim_addr, victim = next(iter(pids.items()))
    killed = []

    def kill_once(done, total):
        if done == 4 and not killed:
            # The tasks the scheduler has on the victim when it dies.
            killed.extend(cluster.processing(workers=[victim_addr])[victim_addr])
            os.kill(victim, signal.SIGKILL)

    path = tmp_path / "killed.jsonl"
    s = study()
    df = s.run(cluster, results=path, progress=kill_once)
    assert killed, "the victim held tasks when it was killed"
    cluster.wait_for_workers(2, timeout=60)
    assert victim_addr not in cluster.scheduler_info()["workers"], "the worker died"
    pd.testing.assert_frame_equal(df, local)
    samples = [json.loads(line)["sample"] for line in path.read_text().splitlines()]
    assert sorted(samples) == list(range(40)), "each sample exactly once in the file"


def test_an_interrupted_study_resumes_without_recomputing(local, tmp_path, monkeypatch):
    path = tmp_path / "results.jsonl"

    class Interrupt(Exception):
        pass

    def stop_at_10(done, total):
        if done == 10:
            raise Interrupt

    with pytest.raises(Interrupt):
        study().run("threads", max_workers=2, results=path, progress=stop_at_10)
    lines = path.read_text().splitlines()
    assert len(lines) == 10
    finished = {json.loads(x)["sample"] for x in lines}
    # A duplicated record and a torn last line (a write cut by the interrupt).
    with open(path, "a") as f:
        f.write(lines[0] + "\n" + lines[1][:25])

    calls = []
    real = st.run.run_sample

    def counting(case_toml, overrides, speeds, solver):
        calls.append(overrides)
        return real(case_toml, overrides, speeds, solver)

    monkeypatch.setattr(st.run, "run_sample", counting)
    s = study()
    with pytest.warns(UserWarning, match="torn"):
        df = s.run("threads", max_workers=2, results=path)
    assert len(calls) == s.executed == 30
    recomputed = {i for i in range(40) if s.sample_overrides(i) in calls}
    assert recomputed.isdisjoint(finished)
    pd.testing.assert_frame_equal(df, local)
    # Nothing left: a third run executes nothing.
    calls.clear()
    assert study().run(results=path).equals(df) and not calls


def test_a_results_file_of_another_study_is_refused(tmp_path):
    path = tmp_path / "r.jsonl"
    design = st.full_grid({"B.hinge.stiffness": [0.18]})
    study(design).run(results=path)
    other = st.Study(fw.Case.duke(), design, overrides=CHEAP, speeds=SPEEDS[:3])
    with pytest.raises(ValueError, match="another study"):
        other.run(results=path)


def test_failing_samples_are_recorded_and_the_study_goes_on():
    design = pd.DataFrame(
        {
            # C meshed 400 x 1: its plate modes' Lanczos does not converge (a numerical failure)
            "C.mesh[0]": [8, 400, 8],
            "C.mesh[1]": [8, 1, 8],
            "B.thickness": [2.54e-4, 2.54e-4, -1.0],
        }
    )
    df = study(design).run()
    assert df.loc[0, "kind"] == "flutter"
    assert df.loc[1, "kind"] == "error" and df.loc[1, "error_kind"] == "NoConvergenceError"
    assert "Lanczos" in df.loc[1, "error"]
    assert df.loc[2, "error_kind"] == "input" and "thickness" in df.loc[2, "error"]
    assert np.isnan(df.loc[1, "critical_speed"]) and np.isnan(df.loc[2, "critical_speed"])
    s = st.statistics(df)
    assert s.loc["count", "critical_speed"] == 1 and s.loc["failed", "critical_speed"] == 2


@pytest.mark.parametrize(
    "make, match",
    [
        (lambda: study(st.monte_carlo([st.Uniform("B.spam", 0, 1)], 4)), "B.spam: unknown"),
        (lambda: study(st.monte_carlo([st.Uniform("A.material", 0, 1)], 4)), "A.material: not a numeric"),
        (lambda: study(st.monte_carlo([st.Uniform("A.mesh", 0, 1)], 4)), "A.mesh: not a numeric"),
        (lambda: study(st.monte_carlo([st.Uniform("A.strips", 2, 4)], 4)), "A.strips: an integer"),
        (lambda: st.Uniform("B.span", 0.2, 0.1), "B.span: inverted"),
        (lambda: st.TruncatedNormal("flow.density", 1.2, 0.1, 1.3, 1.1), "flow.density: inverted"),
        (lambda: st.Normal("flow.density", 1.2, -0.1), "flow.density: std"),
        (lambda: st.latin_hypercube(PARAMS, 0), "n: the number of samples"),
        (lambda: study(st.monte_carlo(PARAMS, 4).iloc[:0]), "zero samples"),
        (lambda: st.saltelli(PARAMS, 12), "power of two"),
        (lambda: st.monte_carlo([PARAMS[0], st.Uniform("B.span", 0.1, 0.2)], 4), "B.span: .* twice"),
    ],
)
def test_bad_input_names_the_key(make, match):
    with pytest.raises(ValueError, match=match):
        make()


def test_designs_follow_their_distributions():
    grid = st.full_grid({"B.hinge.stiffness": [0.1, 0.2], ("B.fold_angle",): [0, 15, 30]})
    assert len(grid) == 6 and list(grid.iloc[-1]) == [0.2, 30]
    lhs = st.latin_hypercube(PARAMS, 64, seed=1)
    # One sample per stratum of 1/64 in every uniform coordinate.
    u = (lhs["B.span"] - 0.16) / 0.04
    assert sorted(np.floor(u * 64).astype(int)) == list(range(64))
    sob = st.sobol_sequence(PARAMS, 64, seed=1)
    assert sob["modes.damping_ratio"].between(0.0, 0.03).all()
    mc = st.monte_carlo([st.Normal("flow.density", 1.2, 0.03)], 2000, seed=2)
    assert abs(mc["flow.density"].mean() - 1.2) < 4 * 0.03 / np.sqrt(2000)


def test_sobol_indices_rank_the_density_first():
    # U_f of a flutter boundary moves with the air density (dynamic pressure);
    # the hinge stiffness K_A over 0.15-0.21 N m/rad barely moves it (Fig. 9).
    params = [st.Uniform("flow.density", 1.0, 1.4), st.Uniform("B.hinge.stiffness", 0.15, 0.21)]
    design = st.saltelli(params, 16, seed=3)
    df = study(design).run(max_workers=2)
    si = st.sobol_indices(params, df, seed=3)
    assert list(si.index) == ["flow.density", "B.hinge.stiffness"]
    assert si.loc["flow.density", "ST"] > 0.8 and si.loc["B.hinge.stiffness", "ST"] < 0.05
    with pytest.raises(ValueError, match="not a Saltelli design"):
        st.sobol_indices(params, df.iloc[:-1])


def test_plots(local):
    pytest.importorskip("matplotlib")
    import matplotlib

    matplotlib.use("Agg")
    fig = st.plot.uf_distribution(local)
    assert len(fig.axes) == 2
    si = pd.DataFrame(
        {"S1": [0.6, 0.1], "S1_conf": [0.1, 0.05], "ST": [0.7, 0.2], "ST_conf": [0.1, 0.05]},
        index=["a", "b"],
    )
    assert len(st.plot.sobol_bars(si).axes) == 1
    assert len(st.plot.uf_map(local, "B.span", "flow.density").axes) == 2
    grid = st.full_grid({"B.span": [0.16, 0.2], "flow.density": [1.1, 1.3]})
    g = study(grid).run()
    assert len(st.plot.uf_map(g, "B.span", "flow.density").axes) == 2
