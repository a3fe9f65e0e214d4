"""`sweep`: grid or random search over any parameters, on the executors of :func:`optimize`.

``function(**point)`` is called once per point (a gain, a duration, a seed...), wherever the
executor runs it; the values come back in the order of the points, a point whose call raised
with its error instead.
"""

from __future__ import annotations

import itertools
import math
from collections.abc import Callable, Mapping, Sequence
from dataclasses import dataclass
from typing import Any

import numpy as np

from ..errors import InvalidParameterError
from .executors import Executor, as_executor

__all__ = ["sweep", "SweepResult"]


@dataclass(frozen=True)
class SweepResult:
    """The points of a sweep and what the function gave at each.

    Attributes
    ----------
    points : tuple of dict
        The parameter values, in order.
    values : tuple
        ``function(**point)``, or None where it raised.
    errors : tuple of (str or None)
        Why a call raised.
    """

    points: tuple[dict[str, Any], ...]
    values: tuple[Any, ...]
    errors: tuple[str | None, ...]

    @property
    def best(self) -> dict[str, Any]:
        """The point with the smallest (numeric, finite) value."""
        scores = [float(v) if v is not None and np.ndim(v) == 0 else math.inf
                  for v in self.values]
        if not scores or not math.isfinite(min(scores)):
            raise InvalidParameterError("no point of the sweep gave a finite number")
        return self.points[int(np.argmin(scores))]


class _Call:
    def __init__(self, function: Callable[..., Any]) -> None:
        self.function = function

    def __call__(self, point: dict[str, Any]) -> Any:
        return self.function(**point)


def sweep(function: Callable[..., Any], grid: Mapping[str, Sequence[Any]] | None = None, *,
          space: Mapping[str, tuple[float, float] | Sequence[Any]] | None = None,
          samples: int | None = None, seed: int = 0,
          executor: str | Executor = "sequential") -> SweepResult:
    """Evaluate ``function(**point)`` on a grid or on random points.

    Parameters
    ----------
    function : callable
        Called with one keyword argument per parameter.
    grid : dict of str to sequence, optional
        Every combination of the listed values (a Cartesian product, in row-major order).
    space : dict of str to (low, high) or sequence, optional
        Random search: a pair of floats is a uniform interval, a list a choice.
    samples : int, optional
        Number of random points (with ``space``).
    seed : int
        Seed of the random points.
    executor : {"sequential", "processes", "ray"} or Executor
        Where the calls run.
    """
    if (grid is None) == (space is None):
        raise InvalidParameterError("give either grid= or space= (with samples=)")
    if grid is not None:
        names = list(grid)
        points = [dict(zip(names, combo)) for combo in itertools.product(
            *(list(grid[n]) for n in names))]
    else:
        assert space is not None
        if isinstance(samples, bool) or not isinstance(samples, int) or samples < 1:
            raise InvalidParameterError(f"samples must be a positive integer; got {samples!r}")
        rng = np.random.default_rng(seed)
        points = []
        for _ in range(samples):
            p: dict[str, Any] = {}
            for name, dom in space.items():
                if isinstance(dom, tuple) and len(dom) == 2 and all(
                        isinstance(x, int | float) for x in dom):
                    p[name] = float(rng.uniform(dom[0], dom[1]))
                else:
                    options = list(dom)
                    p[name] = options[int(rng.integers(len(options)))]
            points.append(p)
    runner, owned = as_executor(executor)
    try:
        outs = runner.map(_Call(function), points)
    finally:
        if owned:
            runner.close()
    return SweepResult(tuple(points), tuple(o.value for o in outs), tuple(o.error for o in outs))
