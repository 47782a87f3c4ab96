"""Designs of experiments over case keys: input distributions, full grids,
Monte Carlo, Latin hypercube and Sobol sequences (:mod:`scipy.stats.qmc`),
and Saltelli's design for Sobol indices (SALib).

A *design* is a :class:`pandas.DataFrame` with one row per sample, indexed
by the sample number ``sample`` (0, 1, …), one column per parameter, in the
case's units (m, Pa, deg, N m/rad, …). A parameter is one case key
(``"B.span"``, ``"flow.density"``) or several keys tied to one value
(``("A.le_sweep", "B.le_sweep")``: the duke case's single sweep angle β0).
Bad input raises ``ValueError`` naming the key.
"""

from __future__ import annotations

import itertools
import math
import tomllib
from dataclasses import dataclass
from typing import Any, Iterable, Mapping, Sequence

import numpy as np

Keys = str | Sequence[str]


def _keys(key: Keys) -> tuple[str, ...]:
    keys = (key,) if isinstance(key, str) else tuple(key)
    if not keys or not all(isinstance(k, str) and k for k in keys):
        raise ValueError(f"{key!r}: a parameter needs one or more case key paths")
    return keys


@dataclass(frozen=True)
class _Distribution:
    """Common part of the input distributions: the case key(s) and a name."""

    key: Keys
    name: str | None = None

    @property
    def keys(self) -> tuple[str, ...]:
        return _keys(self.key)

    @property
    def label(self) -> str:
        return self.name or "+".join(self.keys)

    def _check(self) -> None:
        raise NotImplementedError

    def frozen(self):
        """The :mod:`scipy.stats` frozen distribution."""
        raise NotImplementedError

    def ppf(self, q: np.ndarray) -> np.ndarray:
        """Values at the probabilities ``q`` ∈ (0, 1) (inverse CDF)."""
        return self.frozen().ppf(q)

    def salib(self) -> tuple[list[float], str]:
        """SALib's ``bounds`` entry and ``dists`` code."""
        raise NotImplementedError


def _finite(label: str, **values: float) -> None:
    for what, v in values.items():
        if not (isinstance(v, (int, float)) and math.isfinite(v)):
            raise ValueError(f"{label}: {what} must be a finite number, got {v!r}")


@dataclass(frozen=True)
class Uniform(_Distribution):
    """Uniform on [low, high] (case units)."""

    low: float = 0.0
    high: float = 1.0

    def __init__(self, key: Keys, low: float, high: float, name: str | None = None):
        object.__setattr__(self, "key", key)
        object.__setattr__(self, "name", name)
        object.__setattr__(self, "low", low)
        object.__setattr__(self, "high", high)
        self._check()

    def _check(self) -> None:
        _finite(self.label, low=self.low, high=self.high)
        if not self.low < self.high:
            raise ValueError(
                f"{self.label}: inverted or empty bounds, low = {self.low} must be below "
                f"high = {self.high}"
            )

    def frozen(self):
        from scipy import stats

        return stats.uniform(loc=self.low, scale=self.high - self.low)

    def salib(self):
        return [self.low, self.high], "unif"


@dataclass(frozen=True)
class Normal(_Distribution):
    """Normal with mean and standard deviation (case units)."""

    mean: float = 0.0
    std: float = 1.0

    def __init__(self, key: Keys, mean: float, std: float, name: str | None = None):
        object.__setattr__(self, "key", key)
        object.__setattr__(self, "name", name)
        object.__setattr__(self, "mean", mean)
        object.__setattr__(self, "std", std)
        self._check()

    def _check(self) -> None:
        _finite(self.label, mean=self.mean, std=self.std)
        if not self.std > 0:
            raise ValueError(f"{self.label}: std must be positive, got {self.std}")

    def frozen(self):
        from scipy import stats

        return stats.norm(loc=self.mean, scale=self.std)

    def salib(self):
        return [self.mean, self.std], "norm"


@dataclass(frozen=True)
class TruncatedNormal(_Distribution):
    """Normal(mean, std) truncated to [low, high] (case units): a physical
    quantity with a best estimate and hard limits (a damping ratio ≥ 0)."""

    mean: float = 0.0
    std: float = 1.0
    low: float = -math.inf
    high: float = math.inf

    def __init__(
        self,
        key: Keys,
        mean: float,
        std: float,
        low: float,
        high: float,
        name: str | None = None,
    ):
        for k, v in dict(key=key, name=name, mean=mean, std=std, low=low, high=high).items():
            object.__setattr__(self, k, v)
        self._check()

    def _check(self) -> None:
        _finite(self.label, mean=self.mean, std=self.std, low=self.low, high=self.high)
        if not self.std > 0:
            raise ValueError(f"{self.label}: std must be positive, got {self.std}")
        if not self.low < self.high:
            raise ValueError(
                f"{self.label}: inverted or empty bounds, low = {self.low} must be below "
                f"high = {self.high}"
            )

    def frozen(self):
        from scipy import stats

        a, b = (self.low - self.mean) / self.std, (self.high - self.mean) / self.std
        return stats.truncnorm(a, b, loc=self.mean, scale=self.std)

    def salib(self):
        return [self.low, self.high, self.mean, self.std], "truncnorm"


Distribution = Uniform | Normal | TruncatedNormal


# --- key checks ---------------------------------------------------------------


def _lookup(table: Mapping[str, Any], path: str) -> Any:
    """The value at a key path of a case table (a component by name first:
    ``B.hinge.stiffness``; array elements by index: ``C.mesh[0]``), as the
    case's own overrides read it, or raise ``KeyError``."""
    parts = path.split(".")
    comps = {c.get("name"): c for c in table.get("components", [])}
    node: Any = table
    if parts[0] in comps and parts[0] not in table:
        node, parts = comps[parts[0]], parts[1:]
    for p in parts:
        name, *indices = p.split("[")
        if not isinstance(node, Mapping) or name not in node:
            raise KeyError(path)
        node = node[name]
        for i in indices:
            if not (i.endswith("]") and i[:-1].isdigit()):
                raise KeyError(path)
            if not isinstance(node, list) or int(i[:-1]) >= len(node):
                raise KeyError(path)
            node = node[int(i[:-1])]
    return node


def check_keys(case, keys: Iterable[str], *, integer_ok: bool = False) -> None:
    """Each key must name a number of ``case`` (a float; an integer too when
    ``integer_ok``, for grid levels): ``ValueError`` naming the key if it is
    unknown, not a number (a string, a list, a table) or an integer for a
    continuous distribution. The case itself validates the values."""
    table = tomllib.loads(case.to_toml())
    for key in keys:
        try:
            value = _lookup(table, key)
        except KeyError:
            raise ValueError(f"{key}: unknown case key") from None
        if isinstance(value, bool) or not isinstance(value, (int, float)):
            raise ValueError(
                f"{key}: not a numeric key (it holds {type(value).__name__} {value!r}); "
                "only numbers can be varied"
            )
        if isinstance(value, int) and not integer_ok:
            raise ValueError(
                f"{key}: an integer key (holds {value}); vary it by grid levels, not a "
                "continuous distribution"
            )


def _check_params(params: Sequence[Distribution]) -> None:
    if not params:
        raise ValueError("params: a design needs at least one parameter")
    labels = [p.label for p in params]
    keys = [k for p in params for k in p.keys]
    for what, names in (("parameter name", labels), ("case key", keys)):
        dup = sorted({n for n in names if names.count(n) > 1})
        if dup:
            raise ValueError(f"{dup[0]}: {what} used twice in one design")


def _check_n(n: int) -> None:
    if isinstance(n, bool) or not isinstance(n, (int, np.integer)) or n < 1:
        raise ValueError(f"n: the number of samples must be a positive integer, got {n!r}")


def _frame(params: Sequence[Distribution], values: np.ndarray):
    import pandas as pd

    df = pd.DataFrame(values, columns=[p.label for p in params])
    df.index.name = "sample"
    df.attrs["keys"] = {p.label: list(p.keys) for p in params}
    df.attrs["continuous"] = True  # sampled from distributions: no integer keys
    return df


# --- designs -----------------------------------------------------------------


def _from_unit(params: Sequence[Distribution], u: np.ndarray):
    cols = [p.ppf(u[:, j]) for j, p in enumerate(params)]
    return _frame(params, np.column_stack(cols))


def monte_carlo(params: Sequence[Distribution], n: int, seed: int | None = None):
    """``n`` independent random samples of the parameters."""
    _check_params(params)
    _check_n(n)
    rng = np.random.default_rng(seed)
    return _from_unit(params, rng.random((n, len(params))))


def latin_hypercube(params: Sequence[Distribution], n: int, seed: int | None = None):
    """``n`` samples on a Latin hypercube (``scipy.stats.qmc.LatinHypercube``),
    mapped through each parameter's inverse CDF."""
    from scipy.stats import qmc

    _check_params(params)
    _check_n(n)
    return _from_unit(params, qmc.LatinHypercube(d=len(params), seed=seed).random(n))


def sobol_sequence(params: Sequence[Distribution], n: int, seed: int | None = None):
    """``n`` samples of a scrambled Sobol sequence (``scipy.stats.qmc.Sobol``;
    a power of two keeps its balance), mapped through the inverse CDFs."""
    from scipy.stats import qmc

    _check_params(params)
    _check_n(n)
    sampler = qmc.Sobol(d=len(params), scramble=True, seed=seed)
    if n & (n - 1) == 0:
        u = sampler.random_base2(int(math.log2(n)))
    else:
        import warnings

        with warnings.catch_warnings():
            warnings.simplefilter("ignore", UserWarning)
            u = sampler.random(n)
    return _from_unit(params, u)


def full_grid(levels: Mapping[Keys, Sequence[float]]):
    """Every combination of the given levels (the last key varies fastest):
    ``full_grid({"B.hinge.stiffness": [0.1, 0.18], "C.fold_angle": [0, 30, 60]})``.
    Integer keys (mesh counts, strips) are allowed here."""
    if not levels:
        raise ValueError("levels: a grid needs at least one key")
    labels, keys, axes = [], {}, []
    for key, vals in levels.items():
        ks = _keys(key)
        label = "+".join(ks)
        vals = list(vals)
        if not vals:
            raise ValueError(f"{label}: no levels")
        for v in vals:
            _finite(label, level=v)
        labels.append(label)
        keys[label] = list(ks)
        axes.append(vals)
    import pandas as pd

    df = pd.DataFrame(list(itertools.product(*axes)), columns=labels)
    df.index.name = "sample"
    df.attrs["keys"] = keys
    return df


def salib_problem(params: Sequence[Distribution]) -> dict:
    """The SALib problem dict of the parameters (names, bounds, dists)."""
    _check_params(params)
    bounds, dists = zip(*(p.salib() for p in params))
    return {
        "num_vars": len(params),
        "names": [p.label for p in params],
        "bounds": [list(b) for b in bounds],
        "dists": list(dists),
    }


def saltelli(params: Sequence[Distribution], n: int, seed: int | None = None):
    """Saltelli's design for first-order and total Sobol indices
    (``SALib.sample.sobol.sample``, no second-order terms): ``n × (d + 2)``
    samples for ``d`` parameters; ``n`` a power of two. Analyse the results
    with :func:`foldwing_rs.studies.sobol_indices`."""
    from SALib.sample import sobol as salib_sobol

    _check_n(n)
    if n & (n - 1):
        raise ValueError(f"n: Saltelli's design needs a power of two, got {n}")
    problem = salib_problem(params)
    x = salib_sobol.sample(problem, n, calc_second_order=False, seed=seed)
    df = _frame(params, x)
    df.attrs["salib"] = {"problem": problem, "n": n}
    return df
