"""What the position DMP and the quaternion DMP share: gains, basis, fast copies."""

from __future__ import annotations

from collections.abc import Callable
from typing import Any, ClassVar, TypeVar

import numpy as np
import numpy.typing as npt

from .._validation import unchecked
from ..errors import InvalidParameterError
from .canonical_system import CanonicalSystem
from .forcing_term import ForcingTerm
from .goal import FirstOrderGoal, SecondOrderGoal
from .transformation_system import TransformationSystem

T = TypeVar("T", bound="DMPBase")
#: A coupling term ``C(t, y, dy) -> (n,)``, added to ``tau dz/dt``.
Coupling = Callable[[float, np.ndarray, np.ndarray], npt.ArrayLike]
GoalFilter = FirstOrderGoal | SecondOrderGoal


class DMPBase:
    """Mixin of :class:`DMP` and :class:`QuaternionDMP`: the parameters read off their parts."""

    canonical: CanonicalSystem
    forcing_term: ForcingTerm
    transformation: TransformationSystem
    _FIELDS: ClassVar[tuple[str, ...]] = ()

    @property
    def n_basis(self) -> int:
        """Number of basis functions ``N``."""
        return self.forcing_term.n_basis

    @property
    def alpha_z(self) -> float:
        """Damping gain."""
        return self.transformation.alpha_z

    @property
    def beta_z(self) -> float:
        """Stiffness gain."""
        return self.transformation.beta_z

    @property
    def alpha_s(self) -> float:
        """Phase decay rate (discrete)."""
        return self.canonical.alpha_s

    def _copy_with(self: T, **fields: Any) -> T:
        """Copy with fields replaced, trusting already validated arrays (made read-only)."""
        values = {k: fields.get(k, getattr(self, k)) for k in self._FIELDS}
        return unchecked(type(self), {**values, "_cache": {}})


_PLAIN = (int, float, type(None))
#: The validated, immutable parts of a discrete DMP with the default basis, by
#: ``(n_basis, alpha_z, beta_z, alpha_s)``: a new DMP built alike validates nothing twice.
_DISCRETE_PARTS: dict[tuple[Any, ...],
                      tuple[CanonicalSystem, ForcingTerm, TransformationSystem]] = {}


def discrete_parts(n_basis: int, alpha_z: float, beta_z: float | None, alpha_s: float,
                   centers: npt.ArrayLike | None, widths: npt.ArrayLike | None
                   ) -> tuple[CanonicalSystem, ForcingTerm, TransformationSystem]:
    """The canonical system, Gaussian basis and gains of ``DMP.discrete`` (validated here).

    With the default centres and widths and plain ``int``/``float`` arguments the parts are
    kept (32 sets at most): they are immutable, so DMPs built alike share them.
    """
    key: tuple[Any, ...] | None = None
    if centers is None and widths is None:
        key = (n_basis, alpha_z, beta_z, alpha_s)
        if not all(type(v) in _PLAIN for v in key):
            key = None  # True == 1 and numpy scalars are not keys: validated every time
    parts = None if key is None else _DISCRETE_PARTS.get(key)
    if parts is None:
        cs = CanonicalSystem.discrete(alpha_s)
        parts = (cs, ForcingTerm.gaussian(n_basis, cs.alpha_s, centers, widths),
                 TransformationSystem(alpha_z, beta_z))
        if key is not None:
            if len(_DISCRETE_PARTS) >= 32:
                _DISCRETE_PARTS.clear()
            _DISCRETE_PARTS[key] = parts
    return parts


def _count(x: object, name: str) -> int:
    if isinstance(x, bool) or not isinstance(x, int | np.integer) or x < 1:
        raise InvalidParameterError(f"{name} must be a positive integer; got {x!r}")
    return int(x)
