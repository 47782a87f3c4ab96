#!/usr/bin/env python3
"""The duke uncertainty study of docs/uncertainty.md: a 256-sample Monte
Carlo of the critical flutter speed at θ_C = 0° over the assumed inputs of
crates/fw-core/src/case/duke.toml, and their Sobol indices (Saltelli's
design, SALib).

    .venv/bin/python scripts/duke_uncertainty.py run      # the studies (resumable, ~10 min on 2 cores)
    .venv/bin/python scripts/duke_uncertainty.py render   # docs/uncertainty.md and its figures

`run` appends to the results files in docs/uncertainty/ (JSON lines; an
interrupted run resumes); `render` writes the document and figures from
those files only. tests/python/test_uncertainty_doc.py re-renders the
document from the committed files, fails when it is stale, and recomputes
a few samples to show the files are what the code computes.
"""

from __future__ import annotations

import sys
from pathlib import Path

import numpy as np

import foldwing_rs as fw
from foldwing_rs import studies as st

ROOT = Path(__file__).resolve().parents[1]
DATA = ROOT / "docs" / "uncertainty"
DOC = ROOT / "docs" / "uncertainty.md"
MC_FILE = DATA / "duke_mc.jsonl"
SOBOL_FILE = DATA / "duke_sobol.jsonl"
MC_SAMPLES, MC_SEED = 256, 20260101
SOBOL_N, SOBOL_SEED = 64, 20260102
SPEEDS = list(np.round(np.arange(5.0, 40.0 + 1e-9, 0.25), 10))  # duke.toml's flow.speeds
FIXED = {"C.fold_angle": 0.0}  # θ_C = 0° (the duke nominal)

# The assumed inputs of duke.toml ([assumed] labels), the range of each and
# why. Quoted inputs ([paper]: thicknesses, root chord, hinge points and
# stiffness, fold angles, mesh and lattice counts) stay fixed; so do the
# discrete choices (modes.system_modes) and the formulation.
INPUTS = [
    (
        st.Uniform("flow.density", 1.14, 1.23),
        "1.225 (ISA sea level)",
        "laboratory air at the test site's ~120 m elevation and 15–30 °C is 1.15–1.21 kg/m³ "
        "(ρ = p/RT, p ≈ 99.8 kPa); the range also keeps sea-level standard air",
    ),
    (
        st.Uniform("modes.damping_ratio", 0.0, 0.03),
        "0 (none stated)",
        "light structural damping of thin metal plates with riveted/pinned hinges is "
        "0.5–2 % of critical; 0 (the assumption) to 3 %",
    ),
    (
        st.Uniform("lattice.wake_relaxation", 0.95, 0.995),
        "0.99 (Hall's factor)",
        "the paper gives no value; relaxation factors of 0.95–0.995 are used with Hall's "
        "truncated-wake technique",
    ),
    (
        st.Uniform("materials.lucite.youngs_modulus", 2.4e9, 3.4e9),
        "3.1 GPa (handbook)",
        "handbook range of cast PMMA (Lucite) at room temperature",
    ),
    (
        st.Uniform("materials.aluminium.youngs_modulus", 68.0e9, 73.0e9),
        "69 GPa (handbook)",
        "the alloy is not named: 68.9 GPa (6061) to 73.1 GPa (2024)",
    ),
    (
        st.Uniform("materials.aluminium.density", 2660.0, 2810.0),
        "2700 kg/m³ (handbook)",
        "1100/6061 (2700–2710) to 7075 (2810) and the lighter 5xxx alloys (2660)",
    ),
    (
        st.Uniform("A.span", 0.0648, 0.0876),
        "7.62 cm (3 strips of 2.54 cm)",
        "the strip width is not stated; ±15 % (strips of 2.16–2.92 cm)",
    ),
    (
        st.Uniform("B.span", 0.1511, 0.2045),
        "17.78 cm (7 strips of 2.54 cm)",
        "as A.span, ±15 %",
    ),
    (
        st.Uniform("C.span", 0.1295, 0.1753),
        "15.24 cm (6 strips of 2.54 cm)",
        "as A.span, ±15 %",
    ),
    (
        st.Uniform(("A.le_sweep", "B.le_sweep"), 35.66, 41.66, name="A+B.le_sweep"),
        "38.66° (tan β0 = 0.8)",
        "one sweep β0 for A and B (Eq. 1); ±3° (the trailing edge then sweeps by the "
        "difference, the chords stay on the lattice)",
    ),
    (
        st.Uniform("C.le_sweep", 18.80, 24.80),
        "21.80° (tan⁻¹ 0.4)",
        "±3°, as β0",
    ),
]
PARAMS = [p for p, _, _ in INPUTS]


def studies():
    case = fw.Case.duke()
    mc = st.Study(case, st.monte_carlo(PARAMS, MC_SAMPLES, seed=MC_SEED), overrides=FIXED, speeds=SPEEDS)
    sob = st.Study(case, st.saltelli(PARAMS, SOBOL_N, seed=SOBOL_SEED), overrides=FIXED, speeds=SPEEDS)
    return mc, sob


def run() -> None:
    DATA.mkdir(parents=True, exist_ok=True)
    mc, sob = studies()
    for name, s, path in (("Monte Carlo", mc, MC_FILE), ("Saltelli", sob, SOBOL_FILE)):
        total = len(s.design)

        def progress(done, total=total, name=name):
            if done % 16 == 0 or done == total:
                print(f"{name}: {done}/{total}", file=sys.stderr, flush=True)

        s.run("threads", max_workers=2, results=path, progress=progress)


def results():
    """The two result frames, read from the committed files (no computing)."""
    mc, sob = studies()
    out = []
    for s, path in ((mc, MC_FILE), (sob, SOBOL_FILE)):
        done = s.read_results(path)
        missing = len(s.design) - len(done)
        if missing:
            raise SystemExit(f"{path}: {missing} samples not computed; run `duke_uncertainty.py run`")
        out.append(s._frame(done))
    return out


def _f(x, nd=2):
    return f"{x:.{nd}f}"


def render_markdown(mc_df, sob_df) -> str:
    stats = st.statistics(mc_df)
    si = st.sobol_indices(PARAMS, sob_df, seed=SOBOL_SEED)
    u = mc_df["critical_speed"].to_numpy(float)
    kinds = mc_df["kind"].value_counts().to_dict()
    nominal = 11.35
    p_ge_18 = float(np.mean(u >= 18.0))
    ranked = si.sort_values("ST", ascending=False)
    top, second = ranked.index[0], ranked.index[1]
    sx = stats["critical_speed"]
    sf = stats["critical_frequency_hz"]
    corr = {
        p.label: float(np.corrcoef(mc_df[p.label].to_numpy(float), u)[0, 1]) for p in PARAMS
    }
    if p_ge_18 == 0:
        verdict = (
            "No sample reaches the measured speed: within these ranges, neither one input "
            "nor all of them together closes the gap, which lies outside them (a span or "
            "planform further from the reconstruction, or the structural model itself: the "
            "converged formulation of docs/flutter_validation.md moves the nominal to "
            "9.04 m/s, the other way)."
        )
    else:
        verdict = "Some samples reach the measured speed; the inputs above decide which."
    lines = [
        "# Uncertainty of the duke flutter speed",
        "",
        "Generated by `scripts/duke_uncertainty.py render` from the committed results "
        "(`docs/uncertainty/duke_mc.jsonl`, `docs/uncertainty/duke_sobol.jsonl`, written by "
        "`scripts/duke_uncertainty.py run`); `tests/python/test_uncertainty_doc.py` fails when "
        "this text is stale and recomputes samples of both files. The figures are regenerated "
        "by the same `render` (the test checks the text and numbers, not the pixels).",
        "",
        "How far can the predicted critical flutter speed of the duke case (θ_B = 30°, "
        "θ_C = 0°, K_A = K_B = 0.18 N m/rad, the paper formulation of "
        "`crates/fw-core/src/case/duke.toml`, nominal 11.35 m/s, 11.02 Hz) move given the "
        "inputs the paper does not state? The measured flutter is 18–19.2 m/s "
        "(paper Sec. IV.B; docs/flutter_validation.md): the 11–19 m/s question.",
        "",
        "## The assumed inputs and their ranges",
        "",
        "Every `[assumed]` continuous input of duke.toml, independent and uniform over the "
        "range given (the quoted inputs, the discrete choices — retained modes, "
        "formulation — and the fold angles stay at their values):",
        "",
        "| input | duke.toml | range | why |",
        "|---|---|---|---|",
    ]
    for p, nominal_text, why in INPUTS:
        lo, hi = p.low, p.high
        rng = f"{lo:.4g} – {hi:.4g}"
        lines.append(f"| `{p.label}` | {nominal_text} | {rng} | {why} |")
    lines += [
        "",
        f"Speeds 5–40 m/s by 0.25 (duke.toml's grid), fast solver. Monte Carlo: "
        f"{MC_SAMPLES} independent samples (seed {MC_SEED}). Sobol indices: Saltelli's "
        f"design with N = {SOBOL_N} (SALib, first-order and total, no second-order terms; "
        f"{len(sob_df)} samples, seed {SOBOL_SEED}), 95 % bootstrap confidence half-widths.",
        "",
        "## Monte Carlo of the critical speed",
        "",
        "Kinds of the lowest instability over the samples: "
        + ", ".join(f"{k} {v}" for k, v in sorted(kinds.items()))
        + ".",
        "",
        "| quantity | mean | std | 5 % | 25 % | median | 75 % | 95 % | min | max |",
        "|---|---|---|---|---|---|---|---|---|---|",
        "| U_f [m/s] | "
        + " | ".join(_f(sx[k]) for k in ("mean", "std", "p05", "p25", "p50", "p75", "p95", "min", "max"))
        + " |",
        "| f_f [Hz] | "
        + " | ".join(_f(sf[k]) for k in ("mean", "std", "p05", "p25", "p50", "p75", "p95", "min", "max"))
        + " |",
        "",
        f"Standard error of the mean U_f: {_f(sx['sem'], 3)} m/s. "
        f"Samples at or above 18 m/s: {int(np.sum(u >= 18.0))} of {len(u)} "
        f"({100 * p_ge_18:.1f} %).",
        "",
        "![Histogram and CDF of U_f](uncertainty/duke_uf.png)",
        "",
        "## Sobol indices of U_f",
        "",
        "| input | S1 | ± | ST | ± | Monte Carlo: correlation r with U_f (r²) |",
        "|---|---|---|---|---|---|",
    ]
    for name, r in ranked.iterrows():
        lines.append(
            f"| `{name}` | {_f(r.S1)} | {_f(r.S1_conf)} | {_f(r.ST)} | {_f(r.ST_conf)} | "
            f"{corr[name]:+.2f} ({corr[name] ** 2:.2f}) |"
        )
    lines += [
        "",
        "Sobol indices are shares of the variance of U_f; an estimate above 1 or below 0 "
        "is sampling noise of the estimator, within its confidence width. The last column "
        "is an independent check from the Monte Carlo samples: r² is the first-order "
        "index of the best linear model of U_f in that input alone.",
        "",
        "![Sobol indices](uncertainty/duke_sobol.png)",
        "",
        "## What it says about 11–19 m/s",
        "",
        f"Within these ranges the critical speed spans {_f(sx['min'])}–{_f(sx['max'])} m/s "
        f"(90 % between {_f(sx['p05'])} and {_f(sx['p95'])} m/s) around the nominal "
        f"{nominal} m/s; {100 * p_ge_18:.1f} % of the samples reach the measured 18 m/s. "
        f"The input that dominates the variance is `{top}` (total index "
        f"{_f(ranked.loc[top, 'ST'])} ± {_f(ranked.loc[top, 'ST_conf'])}), then `{second}` "
        f"({_f(ranked.loc[second, 'ST'])} ± {_f(ranked.loc[second, 'ST_conf'])}); U_f "
        f"{'falls' if corr[top] < 0 else 'rises'} as `{top}` grows (r = {corr[top]:+.2f} "
        "over the Monte Carlo samples). " + verdict,
        "",
        "Read it with its limits: the ranges are judgement (the table says why), the "
        "inputs are taken as independent and uniform, the Saltelli estimate with "
        f"N = {SOBOL_N} has the confidence widths shown (indices within them of each other "
        "are not ranked), and the structure is the paper formulation, whose first "
        "frequencies sit well below the vibration test (docs/validation.md). No input is "
        "tuned toward the paper; model updating against the vibration test is the "
        "separate, declared calibration procedure.",
        "",
        "## Reproduce",
        "",
        "```sh",
        ".venv/bin/python scripts/duke_uncertainty.py run     # resumes from docs/uncertainty/*.jsonl",
        ".venv/bin/python scripts/duke_uncertainty.py render",
        "```",
        "",
        "The same study on a cluster: pass a `dask.distributed.Client` to `Study.run` "
        "(docs/cluster.md).",
        "",
    ]
    return "\n".join(lines)


def render_figures(mc_df, sob_df) -> None:
    import matplotlib

    matplotlib.use("Agg")
    si = st.sobol_indices(PARAMS, sob_df, seed=SOBOL_SEED).sort_values("ST", ascending=False)
    meta = {"Software": None}
    fig = st.plot.uf_distribution(
        mc_df, title=f"duke, θ_C = 0°: U_f over {len(mc_df)} Monte Carlo samples"
    )
    fig.savefig(DATA / "duke_uf.png", dpi=90, metadata=meta)
    fig = st.plot.sobol_bars(si, title=f"Sobol indices of U_f (Saltelli N = {SOBOL_N})")
    fig.savefig(DATA / "duke_sobol.png", dpi=90, metadata=meta)


def render() -> None:
    mc_df, sob_df = results()
    DOC.write_text(render_markdown(mc_df, sob_df), encoding="utf-8")
    render_figures(mc_df, sob_df)


if __name__ == "__main__":
    what = sys.argv[1] if len(sys.argv) > 1 else ""
    if what == "run":
        run()
    elif what == "render":
        render()
    else:
        raise SystemExit(__doc__)
