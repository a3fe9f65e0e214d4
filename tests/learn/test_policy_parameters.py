"""ImpedancePolicy.with_parameters: the validated copy equals what the constructors build."""

import numpy as np
import pytest

from primitives.dmp import DMP
from primitives.eda import Schedule
from primitives.errors import InvalidParameterError, ShapeError
from primitives.learn import ImpedancePolicy


def _public(pol, theta):
    """with_parameters as the public constructors do it (the code before the copy)."""
    th = np.asarray(theta, dtype=float)
    d = pol.virtual
    n_w = d.weights.size
    w = th[:n_w].reshape(d.weights.shape) * d.transformation.stiffness
    k = pol.stiffness
    i = n_w
    if isinstance(k, Schedule):
        lo, hi = pol.bounds
        k = k.with_weights(np.exp(np.clip(th[i:i + k.n_basis], lo[i:i + k.n_basis],
                                          hi[i:i + k.n_basis])))
        i += k.n_basis
    goal = th[i:i + 3] if pol.learn_goal else pol.goal
    dmp = DMP(d.canonical, d.forcing_term, d.transformation, w, pol.duration, pol.start, goal,
              scaled=np.zeros(3, bool))
    return ImpedancePolicy(dmp, pol.start, goal, pol.duration, t0=pol.t0, stiffness=k,
                           damping_ratio=pol.damping_ratio, mass=pol.mass, frame=pol.frame,
                           learn_goal=pol.learn_goal, exploration=pol.exploration_scales)


def _equal(a, b):
    if isinstance(a, np.ndarray):
        assert isinstance(b, np.ndarray) and a.dtype == b.dtype and np.array_equal(a, b)
        assert not a.flags.writeable
    elif isinstance(a, Schedule):
        for name in ("weights", "bounds", "t0", "duration"):
            _equal(getattr(a, name), getattr(b, name))
    else:
        assert type(a) is type(b) and a == b


POLICIES = {
    "schedule": dict(stiffness=Schedule(n_basis=8, value=200.0, bounds=(20.0, 1000.0)), t0=0.2),
    "open_bounds": dict(stiffness=Schedule(n_basis=5, value=300.0), learn_goal=True),
    "constant": dict(stiffness=150.0, mass=2.0, damping_ratio=0.7, frame="tool"),
}


@pytest.mark.parametrize("name", sorted(POLICIES))
def test_with_parameters_equals_the_public_constructors(name):
    rng = np.random.default_rng(len(name))
    fitted = DMP.discrete(3, 8)
    fitted = DMP(fitted.canonical, fitted.forcing_term, fitted.transformation,
                 rng.normal(size=(3, 8)) * 50, 1.0, np.zeros(3), np.ones(3))
    pol = ImpedancePolicy(fitted, [0.1, 0.2, 0.3], [0.5, -0.1, 0.4], 0.8, **POLICIES[name])
    times = np.arange(1200) * 1e-3
    for scale in (0.01, 1.0, 30.0):  # 30: log-stiffness far outside its bounds (clipped)
        th = pol.parameters + rng.normal(size=pol.n_parameters) * scale
        fast, ref = pol.with_parameters(th), _public(pol, th)
        for f in ("start", "goal", "duration", "t0", "stiffness", "damping_ratio", "mass",
                  "frame", "learn_goal", "exploration_scales"):
            _equal(getattr(fast, f), getattr(ref, f))
        for f in DMP._FIELDS:
            _equal(getattr(fast.virtual, f), getattr(ref.virtual, f))
        assert fast.virtual._cache == {} and fast.virtual._cache is not pol.virtual._cache
        assert np.array_equal(fast.parameters, ref.parameters)
        a, b = fast.virtual_trajectory(times), ref.virtual_trajectory(times)
        assert np.array_equal(a.positions, b.positions)
        assert np.array_equal(a.accelerations, b.accelerations)
        assert np.array_equal(fast.gain(times), ref.gain(times))
        pol = fast  # the next step from the copy


def test_with_parameters_still_refuses_bad_input():
    pol = ImpedancePolicy(DMP.discrete(3, 8), np.zeros(3), np.ones(3),
                          stiffness=Schedule(n_basis=4, value=100.0, bounds=(10.0, 500.0)))
    th = pol.parameters
    with pytest.raises(ShapeError, match="theta"):
        pol.with_parameters(th[:-1])
    bad = th.copy()
    bad[0] = np.nan
    with pytest.raises(InvalidParameterError, match="theta"):
        pol.with_parameters(bad)
    huge = th.copy()
    huge[0] = 1e307  # finite, but the weight (times alpha_z beta_z) overflows
    with np.errstate(over="ignore"), pytest.raises(InvalidParameterError,
                                                   match="weights must be finite"):
        pol.with_parameters(huge)
