import math

import numpy as np
import pytest

from primitives.dmp import CanonicalSystem
from primitives.errors import InvalidParameterError


def test_discrete_phase_is_the_closed_form_and_held_before_t0():
    cs = CanonicalSystem.discrete(alpha_s=2.0)
    t = np.array([-1.0, 0.5, 1.0, 3.0])
    s = cs.phase(t, tau=2.0, t0=0.5)
    assert np.allclose(s, [1.0, 1.0, math.exp(-2.0 * 0.5 / 2.0), math.exp(-2.0 * 2.5 / 2.0)])


def test_discrete_step_matches_closed_form():
    cs = CanonicalSystem.discrete(1.5)
    s = 1.0
    for _ in range(1000):
        s = cs.step(s, 1e-3, tau=0.7)
    assert s == pytest.approx(cs.phase(1.0, tau=0.7), rel=1e-12)


def test_rhythmic_phase_wraps_at_two_pi():
    cs = CanonicalSystem.rhythmic()
    tau = 1 / math.pi
    s = cs.phase(np.array([0.0, 1.0, 2.5]), tau=tau)
    assert np.allclose(s, [0.0, math.pi, (2.5 * math.pi) % (2 * math.pi)])
    assert np.all((s >= 0) & (s < 2 * math.pi))


def test_bad_parameters_name_the_argument():
    with pytest.raises(InvalidParameterError, match="alpha_s"):
        CanonicalSystem.discrete(-1.0)
    with pytest.raises(InvalidParameterError, match="kind"):
        CanonicalSystem("periodic")  # type: ignore[arg-type]
    with pytest.raises(InvalidParameterError, match="tau"):
        CanonicalSystem.discrete().phase([0.0], tau=0.0)
