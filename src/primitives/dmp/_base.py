"""What the position DMP and the quaternion DMP share: gains, basis, fast copies."""

from __future__ import annotations

from typing import Any, ClassVar, TypeVar

import numpy as np

from .canonical_system import CanonicalSystem
from .forcing_term import ForcingTerm
from .transformation_system import TransformationSystem

T = TypeVar("T", bound="DMPBase")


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
