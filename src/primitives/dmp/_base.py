"""What the position DMP and the quaternion DMP share: gains, basis, fast copies."""

from __future__ import annotations

from collections.abc import Callable
from typing import Any, ClassVar, TypeVar

import numpy as np
import numpy.typing as npt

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
        obj = object.__new__(type(self))
        for k in self._FIELDS:
            v = fields.get(k, getattr(self, k))
            if isinstance(v, np.ndarray) and v.flags.writeable:
                v.setflags(write=False)
            object.__setattr__(obj, k, v)
        object.__setattr__(obj, "_cache", {})
        return obj


def _count(x: object, name: str) -> int:
    if isinstance(x, bool) or not isinstance(x, int | np.integer) or x < 1:
        raise InvalidParameterError(f"{name} must be a positive integer; got {x!r}")
    return int(x)
