"""The points of a study: a full grid, or a seeded sample of the parameter box (uniform
random, Latin hypercube, scrambled Sobol).

The whole design matrix is made here, in the process that runs the study, before any point
is evaluated: a point's values depend only on the study file (method, seed, its index), not
on how the points are batched or on how many workers evaluate them. Random points are
seeded per point (`numpy.random.default_rng([seed, index])`), so point i is the same in a
study of 100 points and of 10^6. Latin hypercube and Sobol points are a joint construction
of the whole set (scipy.stats.qmc, seeded); Sobol is scrambled and needs no power of two
(scipy warns about balance properties only).
"""

from __future__ import annotations

import warnings
from typing import Any

import numpy as np
from numpy.typing import NDArray

from compiler.design_space.model import Study


def unit_points(study: Study) -> NDArray[Any]:
    """(points, parameters) in [0, 1]; a grid's values include both ends of each range."""
    d = len(study.parameters)
    n = study.points
    if study.method == "grid":
        axes = [np.linspace(0.0, 1.0, p.steps or 1) for p in study.parameters]
        mesh = np.meshgrid(*axes, indexing="ij")
        return np.stack([m.reshape(-1) for m in mesh], axis=1)
    if study.method == "random":
        return np.stack([np.random.default_rng([study.seed, i]).random(d) for i in range(n)])
    from scipy.stats import qmc

    if study.method == "latin-hypercube":
        return np.asarray(qmc.LatinHypercube(d=d, seed=study.seed).random(n))
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", UserWarning)  # "not a power of 2"
        return np.asarray(qmc.Sobol(d=d, scramble=True, seed=study.seed).random(n))


def design_matrix(study: Study) -> NDArray[Any]:
    """(points, parameters) in SI."""
    u = unit_points(study)
    low = np.array([p.low for p in study.parameters])
    high = np.array([p.high for p in study.parameters])
    return low + u * (high - low)
