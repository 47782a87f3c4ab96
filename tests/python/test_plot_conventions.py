"""Issue 16 §4: the conventions of the plots. V–g damping as g = 2ζ,
ζ = Re λ / |λ| (positive unstable), real roots marked; robust damping
limits that contain the zero line and the crossings; the provenance title;
branch labels that do not overlap (bounding boxes from the renderer) on a
coarse duke sweep; branch switches flagged in study plots; examples that
write only into the ignored examples/out/. The duke runs are the cheap
lattice of test_studies.py (2Δx, 8×8 plates, 6 component modes)."""

import ast
import pathlib
import shutil
import subprocess

import numpy as np
import pytest

matplotlib = pytest.importorskip("matplotlib")
matplotlib.use("Agg")

import foldwing_rs as fw  # noqa: E402
from foldwing_rs import plot  # noqa: E402
from matplotlib.text import Text  # noqa: E402

from cheap_duke import CHEAP_DUKE  # noqa: E402

ROOT = pathlib.Path(__file__).resolve().parents[2]
CHEAP = CHEAP_DUKE


def _sweep(branches, speeds):
    """A sweep dict from per-branch complex roots λ [1/s] per speed."""
    lam = [np.asarray(b, dtype=complex) for b in branches]
    return {
        "speeds": list(map(float, speeds)),
        "branches": [
            {"mode": i, "damping": b.real.tolist(), "frequency_hz": (b.imag / (2 * np.pi)).tolist()}
            for i, b in enumerate(lam)
        ],
        "flutter": [],
        "divergence": None,
        "critical": None,
    }


def _overlaps(a, b):
    return a.x0 < b.x1 and b.x0 < a.x1 and a.y0 < b.y1 and b.y0 < a.y1


def _boxes(fig, gid, draw=True):
    if draw:
        fig.canvas.draw()
    r = fig.canvas.get_renderer()
    # the text's own box (an Annotation's extent includes its leader line)
    return [Text.get_window_extent(t, r) for ax in fig.axes for t in ax.texts if t.get_gid() == gid]


def _assert_apart(boxes):
    for i, a in enumerate(boxes):
        for b in boxes[i + 1 :]:
            assert not _overlaps(a, b), (a, b)


def test_damping_values_from_known_roots():
    lam = np.array([-1.0 + 8.0j, 0.5 + 3.0j, -2.0 + 0.0j, 0.0 + 0.0j])
    re, f = lam.real, lam.imag / (2 * np.pi)
    g = plot.damping_values(re, f, "g")
    assert g[:2] == pytest.approx(2 * lam.real[:2] / np.abs(lam[:2]))
    assert g[0] < 0 < g[1]  # positive unstable
    assert np.isnan(g[2]) and np.isnan(g[3])  # real roots: no g
    assert plot.damping_values(re, f, "zeta")[:2] == pytest.approx(g[:2] / 2)
    np.testing.assert_array_equal(plot.damping_values(re, f, "re_lambda"), re)
    with pytest.raises(ValueError, match="damping"):
        plot.damping_values(re, f, "structural")


def test_vg_draws_g_and_marks_real_roots():
    speeds = [5.0, 10.0, 15.0, 20.0]
    d = _sweep([[-1 + 20j, -0.5 + 20j, 0.5 + 20j, 1 + 20j], [-3 + 0j, -1 + 0j, 1 + 0j, 2 + 0j]], speeds)
    fig = plot.vg(d)
    ax = fig.axes[0]
    line = ax.get_lines()[0]
    np.testing.assert_allclose(line.get_ydata(), plot.damping_values(*_re_f(d, 0)))
    marks = [ln for ln in ax.get_lines() if ln.get_marker() == "x"]
    assert len(marks) == 1
    lo, hi = ax.get_ylim()
    np.testing.assert_array_equal(marks[0].get_xdata(), speeds)
    np.testing.assert_array_equal(marks[0].get_ydata(), [lo, lo, hi, hi])  # stable below, unstable above
    assert not [ln for ln in plot.vg(d, damping="re_lambda").axes[0].get_lines() if ln.get_marker() == "x"]


def _re_f(d, i):
    b = d["branches"][i]
    return b["damping"], b["frequency_hz"]


def test_damping_limits_contain_the_crossings_not_the_outliers():
    speeds = np.linspace(5, 30, 6)
    x = (speeds - 5) / 5
    hump = -0.4 + 0.35 * x - 0.06 * x**2  # a hump mode: onset, offset
    near = -0.3 - 0.01 * speeds
    wild = -40.0 - speeds
    re = [hump, near, near - 0.1, wild]
    crossings = plot.zero_crossings(re)
    assert crossings == [(0, 1), (0, 4)]
    lo, hi = plot.damping_limits(re, crossings)
    assert lo < hump.min() and hi > hump.max() and lo < 0 < hi
    assert lo > -10.0  # the wildly damped branch leaves the axes
    d = _sweep([r + 30j for r in re], speeds)
    assert plot.vg(d, damping="re_lambda").axes[0].get_ylim() == pytest.approx((lo, hi))


def test_title_carries_the_provenance_overrides():
    d = _sweep([[-1 + 20j, -0.5 + 20j]], [5.0, 10.0])
    d["title"] = "plain"
    assert plot.title_lines(d, None, "x") == ["plain"]
    d["provenance"] = {
        "title": "duke (Tang & Dowell 2008)",
        "source": "embedded",
        "overrides": ["B.hinge.stiffness=0.35", {"path": "C.fold_angle", "value": 30}, ["flow.density", 1.2]] * 4,
        "version": "0.1.0",
    }
    lines = plot.title_lines(d, None, "x", width=60)
    assert lines[0] == "duke (Tang & Dowell 2008)"
    assert len(lines) > 2 and all(len(x) <= 60 for x in lines)
    body = " ".join(lines[1:])
    assert "B.hinge.stiffness=0.35" in body and "C.fold_angle = 30" in body and "flow.density = 1.2" in body
    sup = plot.vg(d, title="Fig. 10a")._suptitle.get_text()
    assert sup.startswith("Fig. 10a\noverrides: B.hinge.stiffness=0.35")


@pytest.fixture(scope="module")
def coarse_sweep():
    case = fw.Case.duke().with_overrides({**CHEAP, "modes.system_modes": 6})
    return fw.sweep(case, np.arange(6.0, 20.1, 1.0))


def test_duke_vg_limits_and_labels(coarse_sweep):
    d = coarse_sweep.to_dict()
    fig = plot.vg(d)
    ax_g = fig.axes[0]
    lo, hi = ax_g.get_ylim()
    speeds = np.array(d["speeds"])
    onsets = [f for f in d["flutter"] if f["kind"] == "onset"]
    assert onsets
    for f in onsets:  # the crossing and its neighbouring samples are inside
        g = plot.damping_values(*_re_f(d, f["branch"]))
        j = np.searchsorted(speeds, f["speed"])
        assert lo < min(g[j - 1], g[j], 0.0) and max(g[j - 1], g[j], 0.0) < hi
    labels = _boxes(fig, "branch-label")
    assert len(labels) == 2 * len(d["branches"])
    # branch 1 is damped far below the others: it leaves the axes, marked ↓
    assert "branch 1 ↓" in [t.get_text() for t in ax_g.texts]
    _assert_apart(labels + _boxes(fig, "flutter-label", draw=False))
    axes_box = ax_g.get_window_extent()
    assert all(b.x0 >= axes_box.x1 for b in labels)  # outside the axes
    assert all(b.x1 <= fig.bbox.x1 for b in labels)  # inside the figure
    rl = plot.root_locus(d)
    rl.canvas.draw()
    leg = rl.axes[0].get_legend().get_window_extent()
    assert leg.x0 >= rl.axes[0].get_window_extent().x1 and leg.x1 <= rl.bbox.x1  # beside the axes


def test_labels_of_coincident_branches_do_not_overlap():
    speeds = np.linspace(5, 30, 5)
    d = _sweep([-1.0 + 0.02 * k + 40j + 0 * speeds for k in range(12)], speeds)
    d["flutter"] = [{"speed": 10.0 + 0.1 * k, "frequency_hz": 6.4, "branch": k, "kind": "onset"} for k in range(4)]
    fig = plot.vg(d, damping="re_lambda")
    labels = _boxes(fig, "branch-label")
    assert len(labels) == 24
    _assert_apart(labels)
    speeds_ = _boxes(fig, "flutter-label", draw=False)
    _assert_apart(speeds_)
    box = fig.axes[0].get_window_extent()
    assert all(box.y0 < b.y0 and b.y1 < box.y1 for b in speeds_)  # inside the axes


def _study(critical, flutter):
    return {"parameter": "B.fold_angle", "values": [0.0, 20.0, 40.0, 60.0], "critical": critical,
            "flutter": flutter, "divergence": [None] * 4}


def test_study_flags_branch_switches_at_the_right_values():
    on = lambda u, b: {"speed": u, "frequency_hz": 5.0, "branch": b, "kind": "onset", "error_estimate": 0.0}  # noqa: E731
    crit = lambda u, kind="flutter": {"speed": u, "frequency_hz": 5.0, "kind": kind}  # noqa: E731
    d = _study(
        [crit(10.0), crit(11.0), crit(9.0), crit(8.0, "divergence")],
        [[on(10.0, 1), on(14.0, 2)], [on(11.0, 1)], [on(9.0, 2), on(9.5, 1)], []],
    )
    assert plot.critical_branches(d) == ["branch 2", "branch 2", "branch 3", "divergence"]
    assert plot.branch_switches(d) == [(1, "branch 2", "branch 3"), (2, "branch 3", "divergence")]
    fig = plot.study(d)
    for ax in fig.axes:
        xs = sorted(ln.get_xdata()[0] for ln in ax.get_lines() if ln.get_gid() == "branch-switch")
        assert xs == [30.0, 50.0]
    notes = [t.get_text() for t in fig.axes[0].texts if t.get_gid() == "branch-switch-note"]
    assert notes == ["critical branch 2 → 3", "critical: branch 3 → divergence"]
    d.pop("flutter")
    assert plot.branch_switches(d) == []  # no flutter points: the branch is unknown


def test_duke_study_flags_the_switch_of_theta_b():
    # θ_B = 80° flutters on another branch than 60° on this lattice.
    case = fw.Case.duke().with_overrides({**CHEAP, "modes.system_modes": 4, "flow.speeds": [6.0, 20.0, 2.0]})
    d = fw.study(case, "B.fold_angle", [60.0, 80.0]).to_dict()
    c = plot.critical_branches(d)
    assert c[0] != c[1] and all(x and x.startswith("branch") for x in c)
    fig = plot.study(d)
    xs = [ln.get_xdata()[0] for ln in fig.axes[0].get_lines() if ln.get_gid() == "branch-switch"]
    assert xs == [70.0]


def test_examples_write_only_into_the_ignored_out_folder():
    ex = ROOT / "examples"
    scripts = sorted(ex.glob("*.py"))
    assert len(scripts) >= 10
    writers = {"savefig", "open", "write_text", "write_bytes", "to_csv", "to_json", "dump", "save"}
    for p in scripts:
        if p.name == "_common.py":
            continue
        tree = ast.parse(p.read_text(), filename=str(p))
        calls = [n.func for n in ast.walk(tree) if isinstance(n, ast.Call)]
        names = [f.attr if isinstance(f, ast.Attribute) else getattr(f, "id", "") for f in calls]
        assert "save" in names, p.name
        # every write goes through _common.save (a bare name imported from _common)
        assert not [n for f, n in zip(calls, names) if n in writers and isinstance(f, ast.Attribute)], p.name
        assert any(isinstance(n, ast.ImportFrom) and n.module == "_common" for n in ast.walk(tree)), p.name
    common = (ex / "_common.py").read_text()
    assert 'OUT = pathlib.Path(__file__).resolve().parent / "out"' in common
    assert "/examples/out" in (ROOT / ".gitignore").read_text().split()
    git = shutil.which("git")
    if git and (ROOT / ".git").exists():
        tracked = subprocess.run([git, "-C", str(ROOT), "ls-files", "examples/out"], capture_output=True, text=True)
        assert tracked.returncode == 0 and tracked.stdout == "", tracked.stdout
