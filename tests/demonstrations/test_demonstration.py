import numpy as np
import pytest

import primitives as pm
from primitives.demonstrations import Demonstration, as_demonstrations
from primitives.errors import InvalidParameterError, ShapeError


def test_pairs_of_different_lengths_and_irregular_times(rng):
    pairs = []
    for m, T in [(50, 1.0), (80, 1.3), (31, 0.7)]:
        t = np.sort(rng.uniform(0.2, 0.2 + T, m))
        pairs.append((t, np.column_stack([t, t**2])))
    ds = as_demonstrations(pairs)
    assert [d.n_samples for d in ds] == [50, 80, 31]
    assert all(d.n_dims == 2 for d in ds)
    for d, (t, y) in zip(ds, pairs):
        assert d.duration == pytest.approx(t[-1] - t[0])
        assert np.array_equal(d.positions, y)
        assert d.phase[0] == 0.0 and d.phase[-1] == 1.0


def test_values_are_read_only_copies():
    y = np.zeros((3, 2))
    d = Demonstration([0, 1, 2], y)
    y[0, 0] = 5.0
    assert d.positions[0, 0] == 0.0
    with pytest.raises(ValueError):
        d.positions[0, 0] = 1.0


def test_one_dimensional_positions_become_a_column():
    d = Demonstration([0.0, 0.5, 1.0], [1.0, 2.0, 3.0])
    assert d.positions.shape == (3, 1)
    t, y = d
    assert np.array_equal(t, [0.0, 0.5, 1.0])


@pytest.mark.parametrize("pairs, match", [
    ([([0, 1, 1], [0, 1, 2])], r"demos\[0\]: times must be strictly increasing"),
    ([([0, 1, 2], [0, 1])], r"demos\[0\]: positions must have shape"),
    ([([0, 1], [0, np.nan])], r"demos\[0\]: positions must be finite"),
    ([([0, 1], [0, 1]), ([0], [0])], r"demos\[1\]: times needs at least 2"),
    ([([0, 1], [0, 1]), ([0, 1], [[0, 0], [1, 1]])], r"demos\[1\] has 2 dimensions"),
    ([np.zeros((3, 2))], r"demos\[0\] must be a Demonstration or a \(t, y\) pair"),
    ([], "at least 1"),
])
def test_bad_demonstrations_name_which_and_why(pairs, match):
    with pytest.raises(InvalidParameterError, match=match):
        as_demonstrations(pairs)


def test_array_is_not_a_list_of_demonstrations():
    with pytest.raises(InvalidParameterError, match="sequence of"):
        as_demonstrations(np.zeros((3, 2)))


def test_required_dimension():
    with pytest.raises(ShapeError, match="expected 3"):
        as_demonstrations([([0, 1], [[0, 0], [1, 1]])], n_dims=3)


def test_retimed_scales_derivatives():
    t = np.linspace(1.0, 3.0, 21)
    d = Demonstration(t, np.sin(t), velocities=np.cos(t))
    n = d.normalized()
    assert n.times[0] == 0.0 and n.times[-1] == pytest.approx(1.0)
    # the same curve in half the time: the velocity is twice as large
    assert np.allclose(n.velocities, 2.0 * d.velocities)
    fd = np.gradient(n.positions[:, 0], n.times)
    assert np.allclose(fd[1:-1], n.velocities[1:-1, 0], atol=0.02)


def test_reachable_lazily_from_the_package():
    assert pm.demonstrations.Demonstration is Demonstration
