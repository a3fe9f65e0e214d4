"""The operators shared by trajectories and actions: ``+`` superposes, a scalar ``*`` weighs.

Both families form a vector space over the reals: trajectories add at the kinematic level
(``sub1 + sub2 + osc``), actions at the torque level (``Z1 + Z2``). The operators are written
once here; each family names its sum node, which flattens nested sums.
"""

from __future__ import annotations

import numbers
from collections.abc import Sequence
from typing import Any, ClassVar

import numpy as np

from .errors import InvalidParameterError

__all__ = ["Superposable", "scalar_weight", "flatten", "sum_terms", "sum_repr"]


def scalar_weight(x: object) -> float | None:
    """``x`` as a finite float weight, None if it is not a real scalar (bool is not)."""
    if isinstance(x, bool) or not isinstance(x, numbers.Real):
        return None
    w = float(x)
    if not np.isfinite(w):
        raise InvalidParameterError(f"weight must be finite; got {x!r}")
    return w


def flatten(sum_type: type[Any], items: Sequence[tuple[float, Any]]
            ) -> tuple[tuple[Any, ...], tuple[float, ...]]:
    """Terms and weights of a weighted sum of ``items``, with nested sums expanded."""
    terms: list[Any] = []
    weights: list[float] = []
    for w, item in items:
        if isinstance(item, sum_type):
            terms += item.terms
            weights += [w * x for x in item.weights]
        else:
            terms.append(item)
            weights.append(w)
    return tuple(terms), tuple(weights)


def sum_terms(terms: Sequence[object], weights: Sequence[float], kind: type
              ) -> tuple[tuple[Any, ...], tuple[float, ...]]:
    """Validated terms and weights of a sum node: every term a ``kind``, one weight each."""
    terms = tuple(terms)
    article = "an" if kind.__name__[0] in "AEIOU" else "a"
    for i, term in enumerate(terms):
        if not isinstance(term, kind):
            raise InvalidParameterError(
                f"terms[{i}] must be {article} {kind.__name__}; got {type(term).__name__}")
    weights = tuple(float(w) for w in weights) or (1.0,) * len(terms)
    if len(weights) != len(terms):
        raise InvalidParameterError(
            f"weights must have one entry per term ({len(terms)}); got {len(weights)}")
    return terms, weights


def sum_repr(terms: Sequence[object], weights: Sequence[float]) -> str:
    """``a + 0.5 * (b)``: the readable form of a weighted sum."""
    return " + ".join(repr(t) if w == 1.0 else f"{w:g} * ({t!r})" for w, t in zip(weights, terms))


class Superposable:
    """Mixin: ``a + b``, ``sum([...])``, ``w * a``, ``a * w``, ``-a`` and ``a - b``.

    Subclasses set ``_KIND`` (what may be added to them) and ``_SUM`` (their sum node, built
    as ``_SUM(terms, weights)``).
    """

    _KIND: ClassVar[type[Any]]
    _SUM: ClassVar[type[Any]]

    def __add__(self, other: object) -> Any:
        if not isinstance(other, self._KIND):
            return NotImplemented
        return self._SUM(*flatten(self._SUM, [(1.0, self), (1.0, other)]))

    def __radd__(self, other: object) -> Any:
        if isinstance(other, int | float) and other == 0:  # sum([...]) starts from 0
            return self
        return NotImplemented

    def __rmul__(self, weight: object) -> Any:
        w = scalar_weight(weight)
        if w is None:
            return NotImplemented
        return self._SUM(*flatten(self._SUM, [(w, self)]))

    __mul__ = __rmul__

    def __neg__(self) -> Any:
        return -1.0 * self

    def __sub__(self, other: object) -> Any:
        if not isinstance(other, self._KIND):
            return NotImplemented
        return self + (-1.0 * other)
