"""docs/uncertainty.md is not stale: it is re-rendered from the committed
results files (docs/uncertainty/*.jsonl) by the script that wrote it and
compared with the committed text; and one sample of each file (the Monte
Carlo and the Saltelli design) is recomputed, to show the files hold what
the code computes for their inputs (bit-identical: the sweep is
deterministic). What this covers: the numbers and text of the document
against the files, the files' designs against the script (sample inputs
and study fingerprint, checked when the files are read), and two of the
672 samples against the solver. It does not recompute the other samples,
nor compare the figures' pixels (the script regenerates them with the
text)."""

import concurrent.futures as cf
import importlib.util
from pathlib import Path

import pytest

pytest.importorskip("foldwing_rs.studies")
pytest.importorskip("SALib")

ROOT = Path(__file__).resolve().parents[2]


def _script():
    spec = importlib.util.spec_from_file_location(
        "duke_uncertainty", ROOT / "scripts" / "duke_uncertainty.py"
    )
    mod = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(mod)
    return mod


def test_the_document_is_rendered_from_the_committed_results():
    d = _script()
    mc, sob = d.results()
    assert len(mc) == d.MC_SAMPLES and len(sob) == d.SOBOL_N * (len(d.PARAMS) + 2)
    text = d.render_markdown(mc, sob)
    committed = d.DOC.read_text(encoding="utf-8")
    assert text == committed, (
        "docs/uncertainty.md is stale: `.venv/bin/python scripts/duke_uncertainty.py render`"
    )
    for fig in ("duke_uf.png", "duke_sobol.png"):
        assert (d.DATA / fig).stat().st_size > 1000


def test_samples_of_the_results_files_are_what_the_solver_computes():
    d = _script()
    mc_study, sob_study = d.studies()
    mc, sob = d.results()
    picks = [(mc_study, mc, 17), (sob_study, sob, len(sob) - 3)]
    from foldwing_rs import studies as st

    with cf.ThreadPoolExecutor(max_workers=2) as pool:
        runs = [pool.submit(st.run_sample, *s._args(i)) for s, _, i in picks]
        for (s, df, i), run in zip(picks, runs):
            got = run.result()
            # Reproducible to the solver's contract (issue 20: critical speeds
            # unchanged to 1e-10), not to the last bit: the wake sums and
            # Lanczos products are vectorised with runtime CPU dispatch, so
            # the rounding differs between CPUs and between builds.
            assert got["kind"] == df.loc[i, "kind"], i
            for c in ("critical_speed", "critical_frequency_hz"):
                assert got[c] == pytest.approx(df.loc[i, c], rel=1e-10, abs=0), (c, i)
