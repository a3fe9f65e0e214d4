r"""Submovements: smooth point-to-point movements with a unimodal speed profile of finite support.

A submovement from ``start`` to ``goal`` that starts at ``t0`` and lasts ``D`` is

.. math:: x_0(t) = x_s + (x_g - x_s)\, s(u), \qquad u = \mathrm{clip}((t - t_0)/D, 0, 1),

where the *profile* :math:`s : [0, 1] \to [0, 1]` rises from 0 to 1 and its derivative (the
normalised speed, the paper's :math:`\hat\sigma` up to its amplitude) is zero outside
:math:`(0, 1)` and has a single peak. Before ``t0`` the position is held at ``start``, after
``t0 + D`` exactly at ``goal``.

Profiles
--------
``"minimum_jerk"``
    :math:`s = 10u^3 - 15u^4 + 6u^5` (Flash and Hogan; the paper's Eq. of :math:`f_{MJT}`).
``"minimum_snap"``
    :math:`s = 35u^4 - 84u^5 + 70u^6 - 20u^7`: a narrower symmetric bell, continuous jerk.
``"skewed"``
    the beta profile :class:`BetaProfile` ``(2, 4)``: speed :math:`\propto u^2 (1 - u)^4`,
    peaking early at :math:`u = 1/3` (the asymmetric bell of fast human reaches).

Any :class:`Profile` instance may be passed; :class:`BetaProfile` ``(a, b)`` gives the family
with speed :math:`\propto u^a (1 - u)^b` (minimum jerk is ``(2, 2)``, minimum snap ``(3, 3)``).
"""

from __future__ import annotations

import abc
from dataclasses import dataclass

import numpy as np
import numpy.typing as npt

from .._validation import as_real_array, as_vector, positive, readonly, real
from ..errors import InvalidParameterError, ShapeError, UnknownNameError
from ..trajectory import Trajectory
from ._format import fmt as _fmt

__all__ = [
    "Profile",
    "MinimumJerk",
    "MinimumSnap",
    "BetaProfile",
    "PROFILES",
    "as_profile",
    "Submovement",
]


class Profile(abc.ABC):
    """A normalised submovement shape ``s(u)`` on ``[0, 1]`` with ``s(0) = 0`` and ``s(1) = 1``.

    Subclasses implement :meth:`evaluate` for ``u`` in ``[0, 1]``; ``s'`` must vanish at both
    ends and have a single maximum inside.
    """

    name: str = "profile"

    @abc.abstractmethod
    def evaluate(self, u: np.ndarray, order: int) -> np.ndarray:
        """Return the derivative of order 0, 1 or 2 of ``s(u)`` at ``u`` in [0, 1]."""

    @property
    def peak(self) -> float:
        """Phase ``u`` of the speed peak (numerically, on a fine grid)."""
        u = np.linspace(0.0, 1.0, 10001)
        return float(u[np.argmax(self.evaluate(u, 1))])

    def __repr__(self) -> str:
        return self.name


class _Polynomial(Profile):
    coefficients: tuple[float, ...]  # s(u) = sum c_i u^i

    def evaluate(self, u: np.ndarray, order: int) -> np.ndarray:
        c = np.polynomial.polynomial.polyder(self.coefficients, order) if order else (
            self.coefficients)
        return np.polynomial.polynomial.polyval(u, c)


class MinimumJerk(_Polynomial):
    """Minimum-jerk profile :math:`10u^3 - 15u^4 + 6u^5` (symmetric, peak speed 1.875)."""

    name = "minimum_jerk"
    coefficients = (0.0, 0.0, 0.0, 10.0, -15.0, 6.0)

    def evaluate(self, u: np.ndarray, order: int) -> np.ndarray:
        """Return ``s``, ``s'`` or ``s''`` at ``u`` in [0, 1]."""
        # Horner forms, written out: these are the hot path of every paper example.
        # In place, in the order of u * u * u * (10 - 15 u + 6 u^2), 30 u^2 (1 - u)^2 and
        # 60 u (1 - u) (1 - 2 u): the same values, two temporaries instead of seven.
        if order == 0:
            p = 6.0 * u
            p -= 15.0
            p *= u
            p += 10.0
            c = u * u
            c *= u
            if isinstance(c, np.ndarray) and c.dtype == p.dtype:
                c *= p
                return c
            return c * p  # an integer or boolean u: promoted to float as in the formula
        w = 1.0 - u
        c = (30.0 if order == 1 else 60.0) * u
        if order == 1:
            c *= u
            w *= w
            c *= w
            return c
        c *= w
        c *= 1.0 - 2.0 * u
        return c


class MinimumSnap(_Polynomial):
    """Minimum-snap profile :math:`35u^4 - 84u^5 + 70u^6 - 20u^7` (symmetric, peak speed 2.1875)."""

    name = "minimum_snap"
    coefficients = (0.0, 0.0, 0.0, 0.0, 35.0, -84.0, 70.0, -20.0)


@dataclass(frozen=True, eq=False, repr=False)
class BetaProfile(Profile):
    r"""Speed proportional to :math:`u^a (1 - u)^b`; position the regularised incomplete beta.

    .. math:: s(u) = I_u(a + 1, b + 1), \qquad s'(u) = u^a (1 - u)^b / B(a + 1, b + 1)

    The speed peaks at :math:`u = a / (a + b)`; ``a > b`` skews it late, ``a < b`` early.

    Parameters
    ----------
    a, b : float
        Exponents, at least 1 (so that the acceleration is finite and zero-speed ends hold).
    """

    a: float
    b: float

    def __post_init__(self) -> None:
        for name in ("a", "b"):
            v = positive(getattr(self, name), name)
            if v < 1.0:
                raise InvalidParameterError(f"{name} must be at least 1; got {v!r}")
            object.__setattr__(self, name, v)

    @property
    def name(self) -> str:  # type: ignore[override]
        """Readable name."""
        return f"BetaProfile({self.a:g}, {self.b:g})"

    def evaluate(self, u: np.ndarray, order: int) -> np.ndarray:
        """Return the derivative of order 0, 1 or 2 of ``s`` at ``u`` in [0, 1]."""
        # imported here: scipy.special costs ~0.15 s to import, and only this profile needs it
        from scipy import special

        a, b = self.a, self.b
        if order == 0:
            return special.betainc(a + 1.0, b + 1.0, u)
        norm = 1.0 / special.beta(a + 1.0, b + 1.0)
        if order == 1:
            return norm * u**a * (1.0 - u) ** b
        # d/du [u^a (1-u)^b] = u^(a-1) (1-u)^(b-1) (a (1-u) - b u); exponents >= 0 since a, b >= 1
        return norm * u ** (a - 1.0) * (1.0 - u) ** (b - 1.0) * (a * (1.0 - u) - b * u)

    @property
    def peak(self) -> float:
        """Phase of the speed peak, ``a / (a + b)``."""
        return self.a / (self.a + self.b)


#: The speed profiles a :class:`Submovement` accepts by name: ``"minimum_jerk"`` (the paper's,
#: a quintic with its speed peak at mid-movement), ``"minimum_snap"`` (a degree-7 polynomial,
#: smoother at both ends) and ``"skewed"`` (a beta profile, ``a = 2``, ``b = 4``, whose speed
#: peaks at a third of the movement). Pass a :class:`Profile` instance for any other.
PROFILES: dict[str, Profile] = {
    "minimum_jerk": MinimumJerk(),
    "minimum_snap": MinimumSnap(),
    "skewed": BetaProfile(2.0, 4.0),
}


def as_profile(profile: str | Profile) -> Profile:
    """Accept a profile name (see :data:`PROFILES`) or a :class:`Profile` instance."""
    if isinstance(profile, Profile):
        return profile
    if isinstance(profile, str):
        try:
            return PROFILES[profile]
        except KeyError:
            raise UnknownNameError("profile", profile, PROFILES) from None
    raise InvalidParameterError(
        f"profile must be a name {sorted(PROFILES)} or a Profile; got {type(profile).__name__}"
    )



@dataclass(frozen=True, eq=False, init=False)
class Submovement(Trajectory):
    """A submovement: a smooth movement from ``start`` to ``goal`` in ``duration`` seconds.

    Parameters
    ----------
    start : float or array_like, shape (n,)
        Position before ``t0``. A scalar is repeated to the goal's shape, so a later submovement
        of a sum is written ``Submovement(start=0, goal=displacement, ...)``.
    goal : array_like, shape (n,), optional
        Position from ``t0 + duration`` on. Give either ``goal`` or ``displacement``.
    duration : float
        Duration ``D`` [s], positive.
    t0 : float
        Start time [s].
    profile : str or Profile
        ``"minimum_jerk"`` (default), ``"minimum_snap"``, ``"skewed"`` or a :class:`Profile`.
    displacement : array_like, shape (n,), optional
        ``goal - start``, instead of ``goal``.

    Raises
    ------
    InvalidParameterError
        Non-positive duration, a value that is not finite, neither or both of ``goal`` and
        ``displacement``.
    ShapeError
        ``start`` and ``goal`` of different shapes.

    Examples
    --------
    >>> sub = Submovement(start=[0, 0], goal=[1, 1], duration=1.0, t0=0.3)
    >>> sub.position(1.3).tolist()
    [1.0, 1.0]
    """

    start: np.ndarray
    goal: np.ndarray
    duration: float
    t0: float
    profile: Profile

    def __init__(
        self,
        start: npt.ArrayLike,
        goal: npt.ArrayLike | None = None,
        duration: float | None = None,
        t0: float = 0.0,
        profile: str | Profile = "minimum_jerk",
        *,
        displacement: npt.ArrayLike | None = None,
    ) -> None:
        if (goal is None) == (displacement is None):
            raise InvalidParameterError("give exactly one of goal and displacement")
        if duration is None:
            raise InvalidParameterError("duration is required")
        end_name = "goal" if goal is not None else "displacement"
        end_value = goal if goal is not None else displacement
        assert end_value is not None  # exactly one is given (checked above)
        end = np.atleast_1d(as_real_array(end_value, end_name))
        end = as_vector(end, end_name)
        if end.shape[0] == 0:
            raise ShapeError(f"{end_name} must have at least one dimension; got shape (0,)")
        s = as_real_array(start, "start")
        if s.ndim == 0:
            s = as_vector(s, "start", end.shape[0], broadcast=True)
        else:
            s = as_vector(s, "start")
            if s.shape != end.shape:
                raise ShapeError(
                    f"start and {end_name} must have the same shape; got {s.shape} and "
                    f"{end.shape}")
        g = end if goal is not None else s + end
        if not np.all(np.isfinite(g)):
            raise InvalidParameterError(f"start + displacement must be finite; got {g.tolist()}")
        t0 = real(t0, "t0")
        object.__setattr__(self, "start", readonly(s))
        object.__setattr__(self, "goal", readonly(np.array(g)))
        object.__setattr__(self, "duration", positive(duration, "duration"))
        object.__setattr__(self, "t0", float(t0))
        object.__setattr__(self, "profile", as_profile(profile))

    @property
    def n_dims(self) -> int:
        """Number of dimensions ``n``."""
        return int(self.goal.shape[0])

    @property
    def displacement(self) -> np.ndarray:
        """``goal - start``, shape (n,)."""
        return self.goal - self.start

    @property
    def t_end(self) -> float:
        """End time ``t0 + duration`` [s]."""
        return self.t0 + self.duration

    def _evaluate(self, t: np.ndarray, order: int) -> np.ndarray:
        return np.ascontiguousarray(self._rows(t, order).T)

    def _rows(self, t: np.ndarray, order: int) -> np.ndarray:
        """:meth:`_evaluate` time-last, shape (n, m).

        NumPy then streams rows of ``m`` samples, about twice as fast as rows of ``n``; the
        values are the same.
        """
        D = self.duration
        u = t - self.t0
        u /= D
        np.clip(u, 0.0, 1.0, out=u)
        s = self.profile.evaluate(u, order)
        d = self.goal - self.start
        if order == 0:
            out = np.multiply.outer(d, s)
            out += self.start[:, None]
            # Exactly at the goal once finished (start + (goal - start) * 1 may round off).
            np.copyto(out, self.goal[:, None], where=t >= self.t_end)
            return out
        s = s / D**order
        s[(t <= self.t0) | (t >= self.t_end)] = 0.0  # finite support, also for user profiles
        return d[:, None] * s[None, :]

    def __repr__(self) -> str:
        return (f"Submovement(start={_fmt(self.start)}, goal={_fmt(self.goal)}, "
                f"duration={self.duration:g}, t0={self.t0:g}, profile={self.profile!r})")
