"""Where to look next: a full grid, a scrambled Sobol sequence, or Optuna's NSGA-II.

A sampler proposes batches of candidates (key path -> value) and is told the result rows of
each batch in id order; it never touches the study's store.  Given the same seed and the same
rows told, every sampler proposes the same candidates, so a resumed study replays exactly.
"""

from __future__ import annotations

import itertools
import math
import warnings
from typing import Any, Iterator, Protocol

import numpy as np

from geomgen.explore.study import Study, Variable

Candidate = dict[str, Any]


class Sampler(Protocol):
    """Proposes batches of candidates; told each batch's result rows before the next."""

    def batches(self) -> Iterator[list[Candidate]]:
        """Batches of candidates, in id order; the next is made after ``tell``."""
        ...

    def tell(self, rows: list[dict[str, Any]]) -> None:
        """The result rows of the last batch, in its order."""
        ...


def grid_levels(variables: tuple[Variable, ...], budget: int) -> list[int]:
    """Levels per variable so that the grid has at most ``budget`` points: each list of values
    in full, each range with the same number of levels (at least 2) from what is left.

    Raises:
        ValueError: the lists of values alone make more points than ``budget``.
    """
    discrete = math.prod(len(v.values) for v in variables if v.values)
    ranges = [v for v in variables if not v.values]
    if discrete > budget or (ranges and discrete * 2 ** len(ranges) > budget):
        need = discrete * 2 ** len(ranges)
        raise ValueError(f"a grid over these variables needs a budget of at least {need}")
    k = int(math.floor((budget / discrete) ** (1.0 / len(ranges)) + 1e-9)) if ranges else 0
    while ranges and discrete * (k + 1) ** len(ranges) <= budget:
        k += 1
    while ranges and discrete * k ** len(ranges) > budget:
        k -= 1
    return [len(v.values) if v.values else k for v in variables]


def grid(variables: tuple[Variable, ...], budget: int) -> list[Candidate]:
    """Every combination of each variable's levels (ranges include both ends), the last
    variable varying fastest; at most ``budget`` candidates (see ``grid_levels``)."""
    axes = []
    for v, n in zip(variables, grid_levels(variables, budget)):
        axes.append(list(v.values) if v.values else [v.pick(i / (n - 1)) for i in range(n)])
    out = []
    for combo in itertools.product(*axes):
        out.append({v.key: x for v, x in zip(variables, combo)})
    return _unique(out)


def sobol(variables: tuple[Variable, ...], budget: int, seed: int) -> list[Candidate]:
    """``budget`` points of a scrambled Sobol sequence (``scipy.stats.qmc``, scrambled with ``seed``)."""
    from scipy.stats import qmc
    engine = qmc.Sobol(d=len(variables), scramble=True, seed=seed)
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", UserWarning)       # balance needs a power of 2; any budget is allowed
        points = engine.random(budget)
    return [{v.key: v.pick(float(u)) for v, u in zip(variables, row)} for row in points]


def _unique(cands: list[Candidate]) -> list[Candidate]:
    """Drop repeats (rounded whole-number levels can coincide), keeping the first."""
    seen: set[str] = set()
    out = []
    for c in cands:
        key = repr(sorted(c.items()))
        if key not in seen:
            seen.add(key)
            out.append(c)
    return out


class Fixed:
    """A sampler whose candidates are known up front (grid, Sobol): one batch."""

    def __init__(self, candidates: list[Candidate]) -> None:
        self.candidates = candidates

    def batches(self) -> Iterator[list[Candidate]]:
        """The one batch of every candidate."""
        yield self.candidates

    def tell(self, rows: list[dict[str, Any]]) -> None:
        """Nothing to learn."""


class Nsga2:
    """Optuna's NSGA-II with constraints, a generation (``study.population``) per batch.

    Optuna keeps its trials in memory: the study's own store holds the rows, and a resumed
    study tells the sampler the stored rows again, generation by generation, in id order.
    """

    def __init__(self, study: Study) -> None:
        import optuna
        from optuna.distributions import CategoricalDistribution, FloatDistribution, IntDistribution
        optuna.logging.set_verbosity(optuna.logging.WARNING)
        self.study = study
        sampler = optuna.samplers.NSGAIISampler(population_size=study.population, seed=study.seed)
        self.optuna = optuna.create_study(directions=["minimize" if o.sense == "min" else "maximize"
                                                      for o in study.objectives], sampler=sampler)
        self.dists: dict[str, Any] = {}
        for v in study.variables:
            if v.values:
                self.dists[v.key] = CategoricalDistribution(list(v.values))
            elif v.integer:
                self.dists[v.key] = IntDistribution(int(math.ceil(v.lo)), int(math.floor(v.hi)))  # type: ignore[arg-type]
            else:                   # whole multiples of the resolution from lo (Optuna's step)
                assert v.lo is not None and v.hi is not None
                steps = math.floor((v.hi - v.lo) / v.resolution + 1e-9)
                self.dists[v.key] = FloatDistribution(v.lo, v.lo + steps * v.resolution, step=v.resolution)
        self.trials: list[Any] = []

    def batches(self) -> Iterator[list[Candidate]]:
        """Generations of candidates until the budget is spent."""
        left = self.study.budget
        while left > 0:
            n = min(self.study.population, left)
            self.trials = [self.optuna.ask(self.dists) for _ in range(n)]
            left -= n
            yield [self._values(t.params) for t in self.trials]

    def _values(self, params: dict[str, Any]) -> Candidate:
        """A trial's parameters as the candidate: plain numbers, ranges snapped to the resolution."""
        out = _plain({k: params[k] for k in self.dists})
        for v in self.study.variables:
            if not v.values and not v.integer:
                out[v.key] = v.snap(float(out[v.key]))
        return out

    def tell(self, rows: list[dict[str, Any]]) -> None:
        """Each row's objectives and constraint violation (a failed candidate as failed)."""
        import optuna
        for trial, row in zip(self.trials, rows):
            values = row["objectives"]
            if any(v is None or not np.isfinite(v) for v in values):
                self.optuna.tell(trial, state=optuna.trial.TrialState.FAIL)
                continue
            trial.set_constraint("violation", float(row["violation"]))
            self.optuna.tell(trial, [float(v) for v in values])


def _plain(c: Candidate) -> Candidate:
    return {k: (v.item() if isinstance(v, np.generic) else v) for k, v in c.items()}


def make_sampler(study: Study) -> Sampler:
    """The sampler the study names.

    Raises:
        ValueError: a grid needs a larger budget (see ``grid_levels``).
    """
    if study.sampler == "grid":
        return Fixed(grid(study.variables, study.budget))
    if study.sampler == "sobol":
        return Fixed(sobol(study.variables, study.budget, study.seed))
    return Nsga2(study)
