"""foldwing_rs.simulate and foldwing_rs.lco (docs/timedomain.md) on the duke
lattice at twice its element size with 6 system modes (fast to build): numpy
arrays of the documented shapes, to_dict equal to the CLI's JSON shape, a
diverged run reported with its time, and a ValueError naming the argument
for each bad input."""

import numpy as np
import pytest

import foldwing_rs as fw

COARSE = {
    "lattice.panel_length": 0.02032,
    "A.wake_panels": 30,
    "B.wake_panels": 24,
    "C.wake_panels": 15,
    "modes.system_modes": 6,
}


@pytest.fixture(scope="module")
def coarse():
    return fw.Case.duke().with_overrides(COARSE)


@pytest.fixture(scope="module")
def tiny(coarse):
    """Coarser still (8 x 8 plate meshes, 6 modes per component): for the
    bad-input checks, whose model build is most of their cost."""
    return coarse.with_overrides(
        {"A.mesh": [8, 8], "B.mesh": [8, 8], "C.mesh": [8, 8], "modes.component_modes": 6}
    )


@pytest.fixture(scope="module")
def freeplay(coarse):
    return coarse.with_overrides({"B.hinge.nonlinearity": {"kind": "freeplay", "gap_deg": 0.5}})


def test_simulate_returns_the_series(freeplay):
    r = fw.simulate(freeplay, 9.0, 0.2, every=2)
    dt = 0.02032 / 9.0
    steps = int(np.ceil(0.2 / dt))
    assert r.steps == steps and r.every == 2
    assert r.dt == pytest.approx(dt, rel=1e-12)
    n = steps // 2 + 1
    assert r.time.shape == (n,)
    assert r.time[1] == pytest.approx(2 * dt, rel=1e-12)
    assert r.sensor_names == ["B.tip_te", "C.tip_te"]
    assert r.displacement.shape == (2, n) and r.velocity.shape == (2, n)
    assert len(r.hinge_names) == 8 and r.hinge_names[0] == "B.hinge.points[0]"
    assert r.hinge_rotation_deg.shape == (8, n) and r.hinge_moment.shape == (8, n)
    assert np.all(np.isfinite(r.velocity))
    # The default impulse at B.tip_te starts the motion there.
    assert r.displacement[0, 0] == 0.0 and r.velocity[0, 0] > 0.0
    # Inside the 0.5 deg gap the freeplay hinge carries no moment.
    inside = np.abs(r.hinge_rotation_deg[0]) < 0.25
    assert inside.any() and np.all(r.hinge_moment[0][inside] == 0.0)
    d = r.to_dict()
    assert set(d) >= {"title", "speed", "dt", "steps", "every", "time", "sensors", "hinges", "steady"}
    assert d["sensors"][0]["velocity_m_s"] == pytest.approx(r.velocity[0].tolist())
    assert r.response == d["steady"]["response"] == r.steady["response"]
    assert d["provenance"] == freeplay.provenance


def test_simulate_with_sensor_and_modal_disturbance(coarse):
    r = fw.simulate(coarse, 9.0, 0.05, disturb=["nudot:1=0.01"], sensors=["C.tip_le", "B@0.15,0.05"])
    assert r.sensor_names == ["C.tip_le", "B@0.15,0.05"]
    assert np.all(r.displacement[:, 0] == 0.0)
    assert np.any(r.velocity[:, 0] != 0.0)


def test_lco_reports_every_speed_and_a_blow_up_with_its_time(coarse):
    r = fw.lco(coarse, [9, 13], 1.0)
    assert r.speeds.tolist() == [9.0, 13.0]
    assert r.response == ["stable", "diverged"]
    t = r.diverged_at
    assert t[0] is None and 0.0 < t[1] < 1.0
    for a in (r.velocity_peak, r.velocity_rms, r.frequency_hz, r.displacement_peak, r.hinge_rotation_peak_deg):
        assert a.shape == (2,) and np.all(np.isfinite(a))
    assert r.lco_onset is None and r.sensor == "B.tip_te"
    d = r.to_dict()
    assert [p["response"] for p in d["points"]] == r.response
    assert d["points"][1]["diverged_at"] == t[1]
    assert d["provenance"] == coarse.provenance


def test_simulate_divergence_is_a_solver_error_with_its_time(coarse):
    with pytest.raises(fw.NumericalError, match="diverged at t = "):
        fw.simulate(coarse, 13.0, 1.0)


@pytest.mark.parametrize(
    "kwargs, name",
    [
        ({"speed": 9.0, "duration": 0.0}, "duration"),
        ({"speed": -3.0, "duration": 0.1}, "speed"),
        ({"speed": 1.0, "duration": 0.1}, "speed"),
        ({"speed": 9.0, "duration": 0.1, "disturb": ["kick:1=2"]}, "disturb"),
        ({"speed": 9.0, "duration": 0.1, "disturb": ["nu:99=1"]}, "disturb"),
        ({"speed": 9.0, "duration": 0.1, "sensors": ["B.tip"]}, "sensors"),
        ({"speed": 9.0, "duration": 0.1, "every": 0}, "every"),
        ({"speed": 9.0, "duration": 0.1, "every": -1}, "every"),
        ({"speed": 9.0, "duration": 1e4}, "duration"),
        ({"speed": 9.0, "duration": 0.1, "scheme": "rk4"}, "scheme"),
    ],
)
def test_simulate_bad_input_names_the_argument(tiny, kwargs, name):
    with pytest.raises(ValueError, match=f"^{name}"):
        fw.simulate(tiny, **kwargs)


@pytest.mark.parametrize(
    "kwargs, name",
    [
        ({"speeds": [], "duration": 0.1}, "speeds"),
        ({"speeds": "fast", "duration": 0.1}, "speeds"),
        ({"speeds": [9.0, 1.0], "duration": 0.1}, "speeds"),
        ({"speeds": [9.0], "duration": -1.0}, "duration"),
        ({"speeds": [9.0], "duration": 0.1, "tail_fraction": 1.5}, "tail_fraction"),
    ],
)
def test_lco_bad_input_names_the_argument(tiny, kwargs, name):
    with pytest.raises(ValueError, match=f"^{name}"):
        fw.lco(tiny, **kwargs)


def test_bad_hinge_law_names_the_key(coarse):
    with pytest.raises(ValueError, match=r"components\[1\]\.hinge\.nonlinearity\.gap_deg"):
        coarse.with_overrides({"B.hinge.nonlinearity": {"kind": "freeplay", "gap_deg": -0.5}})
    with pytest.raises(ValueError, match=r"components\[2\]\.hinge\.nonlinearity"):
        coarse.with_overrides({"C.hinge.nonlinearity": {"kind": "wobbly"}})
