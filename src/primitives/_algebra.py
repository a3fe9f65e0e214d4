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
    """``x`` as a finite float weight, None if it is not a real scalar (bool is not).

    ``None`` lets the operator return ``NotImplemented``; a complex scalar is refused with our
    error rather than Python's ``TypeError``, since it is a number, only not a real one.
    """
    if isinstance(x, numbers.Complex) and not isinstance(x, numbers.Real):
        raise InvalidParameterError(f"weight must be a real number; got the complex {x!r}")
    if isinstance(x, bool | np.bool_) or not isinstance(x, numbers.Real):
        return None
    return _weight(x, "weight")


def _weight(x: object, name: str) -> float:
    if isinstance(x, bool | np.bool_) or not isinstance(x, numbers.Real):
        what = "a complex number" if isinstance(x, numbers.Complex) else repr(x)
        raise InvalidParameterError(f"{name} must be a real number; got {what}")
    w = float(x)
    if not np.isfinite(w) or abs(w) > MAX_WEIGHT:
        raise InvalidParameterError(
            f"{name} must be finite and at most {MAX_WEIGHT:g} in magnitude; got {x!r}")
    return w


#: Largest weight accepted: a weighted torque or position stays far from overflow.
MAX_WEIGHT = 1e150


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
    if isinstance(terms, np.ndarray) and terms.ndim == 1:
        terms = terms.tolist()
    if not isinstance(terms, Sequence) or isinstance(terms, str):
        raise InvalidParameterError(
            f"terms must be a sequence of {kind.__name__}s; got {type(terms).__name__}")
    if isinstance(weights, np.ndarray) and weights.ndim == 1:
        weights = weights.tolist()
    if not isinstance(weights, Sequence) or isinstance(weights, str):
        raise InvalidParameterError(
            f"weights must be a sequence of real numbers; got {weights!r}")
    terms = tuple(terms)
    article = "an" if kind.__name__[0] in "AEIOU" else "a"
    for i, term in enumerate(terms):
        if not isinstance(term, kind):
            raise InvalidParameterError(
                f"terms[{i}] must be {article} {kind.__name__}; got {type(term).__name__}")
    weights = tuple(_weight(w, f"weights[{i}]") for i, w in enumerate(weights)) or (
        (1.0,) * len(terms))
    if len(weights) != len(terms):
        raise InvalidParameterError(
            f"weights must have one entry per term ({len(terms)}); got {len(weights)}")
    return terms, weights


def sum_repr(terms: Sequence[object], weights: Sequence[float]) -> str:
    """``a + 0.5 * (b)``: the readable form of a weighted sum."""
    return " + ".join(repr(t) if w == 1.0 else f"{w:g} * ({t!r})" for w, t in zip(weights, terms))


# Operands no primitive can be added to, and that have no addition with a primitive of their
# own: our error instead of Python's TypeError. Other objects get NotImplemented as usual.
_PLAIN = (numbers.Number, str, bytes, list, tuple, dict, np.ndarray, type(None))


class Superposable:
    """Mixin: ``a + b``, ``sum([...])``, ``w * a``, ``a * w``, ``-a`` and ``a - b``.

    Subclasses set ``_KIND`` (what may be added to them) and ``_SUM`` (their sum node, built
    as ``_SUM(terms, weights)``).
    """

    _KIND: ClassVar[type[Any]]
    _SUM: ClassVar[type[Any]]
    # NumPy defers to our operators instead of broadcasting over an array (which would build
    # an object array of sums): ``np.float64(2) * a`` is a weight, ``np.ones(2) * a`` an error.
    __array_ufunc__ = None

    def __add__(self, other: object) -> Any:
        if not isinstance(other, self._KIND):
            if isinstance(other, _PLAIN + (Superposable,)):
                raise self._not_addable(other)
            return NotImplemented
        return self._SUM(*flatten(self._SUM, [(1.0, self), (1.0, other)]))

    def _not_addable(self, other: object) -> InvalidParameterError:
        kind = self._KIND.__name__
        hint = (" (wrap a constant position in primitives.Constant)"
                if kind == "Trajectory" and isinstance(other, _PLAIN) else "")
        return InvalidParameterError(
            f"+ and - combine one {kind} with another: cannot combine {type(other).__name__} "
            f"{other!r:.40} with {type(self).__name__}{hint}")

    def __radd__(self, other: object) -> Any:
        if isinstance(other, numbers.Real) and not isinstance(other, bool) and other == 0:
            # sum([...]) starts from 0 (also np.sum's NumPy zero)
            return self
        if isinstance(other, _PLAIN + (Superposable,)):  # e.g. an action plus a trajectory
            raise self._not_addable(other)
        return NotImplemented

    def __rmul__(self, weight: object) -> Any:
        w = scalar_weight(weight)
        if w is None:
            # No other operand type knows how to weigh a primitive, so say what is expected.
            raise InvalidParameterError(
                f"weight must be a real number (scalar * {type(self).__name__}); "
                f"got {type(weight).__name__} {weight!r:.60}")
        return self._SUM(*flatten(self._SUM, [(w, self)]))

    __mul__ = __rmul__

    def __neg__(self) -> Any:
        return -1.0 * self

    def __rsub__(self, other: object) -> Any:
        if isinstance(other, _PLAIN + (Superposable,)):
            raise self._not_addable(other)
        return NotImplemented

    def __sub__(self, other: object) -> Any:
        if not isinstance(other, self._KIND):
            if isinstance(other, _PLAIN + (Superposable,)):
                raise self._not_addable(other)
            return NotImplemented
        return self + (-1.0 * other)
