"""Design-space and uncertainty studies of foldwing cases (an optional
extra: ``pip install 'foldwing[studies]'`` — pandas, SciPy, SALib,
dask[distributed]).

A study varies case keys over a *design* (one row per sample), runs one
flutter sweep per sample in local threads or on a ``dask.distributed``
cluster, and returns a pandas DataFrame (inputs, critical speed and
frequency, kind, divergence, error). Results stream to a JSON-lines file
from which an interrupted study resumes. Quick start::

    import foldwing_rs as fw
    from foldwing_rs import studies as st
    params = [st.Uniform("B.span", 0.16, 0.20), st.Normal("flow.density", 1.20, 0.02)]
    design = st.latin_hypercube(params, 64, seed=1)
    df = st.Study(fw.Case.duke(), design).run(results="duke_lhs.jsonl")
    st.statistics(df)

See docs/uncertainty.md (the duke Monte Carlo and Sobol study) and
docs/cluster.md (the same on SLURM, PBS or Kubernetes).
"""

from . import plot
from .analysis import sobol_indices, statistics
from .design import (
    Normal,
    TruncatedNormal,
    Uniform,
    check_keys,
    full_grid,
    latin_hypercube,
    monte_carlo,
    salib_problem,
    saltelli,
    sobol_sequence,
)
from .run import RESULT_COLUMNS, Study, run_sample

__all__ = [
    "Normal",
    "RESULT_COLUMNS",
    "Study",
    "TruncatedNormal",
    "Uniform",
    "check_keys",
    "full_grid",
    "latin_hypercube",
    "monte_carlo",
    "plot",
    "run_sample",
    "salib_problem",
    "saltelli",
    "sobol_indices",
    "sobol_sequence",
    "statistics",
]
