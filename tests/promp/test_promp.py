"""The ProMP value: read-only arrays, time scaling, the mean as a trajectory, files."""

import zipfile

import numpy as np
import pytest

import primitives as pm
from primitives._io import atomic_savez
from primitives.errors import FileFormatError, InvalidParameterError, ShapeError
from primitives.promp import ProMP, ProMPMean


def _fitted(seed=0):
    rng = np.random.default_rng(seed)
    demos = []
    for _ in range(6):
        T = rng.uniform(0.8, 1.2)
        t = np.sort(rng.uniform(0, T, 150))
        t[0], t[-1] = 0.0, T
        a = 1 + 0.2 * rng.standard_normal()
        demos.append((t, np.column_stack([a * np.sin(np.pi * t / T), t / T, np.cos(t / T)])))
    return ProMP(3, 12).fit(demos)


def test_arrays_are_read_only_and_the_value_is_frozen():
    p = _fitted()
    for a in (p.weight_mean, p.weight_covariance, p.noise):
        with pytest.raises(ValueError):
            a[0] = 1.0
    with pytest.raises(AttributeError):
        p.duration = 2.0  # type: ignore[misc]


def test_with_duration_replays_the_same_shape_slower():
    p = _fitted()
    q = p.with_duration(2 * p.duration)
    t = np.linspace(0, p.duration, 11)
    assert np.allclose(q.mean(2 * t), p.mean(t))
    assert np.allclose(q.velocity(2 * t), 0.5 * p.velocity(t))
    assert np.allclose(q.std(2 * t), p.std(t))
    assert np.allclose(q.std(2 * t, order=1), 0.5 * p.std(t, order=1))


def test_mean_trajectory_is_a_trajectory_with_consistent_derivatives():
    p = _fitted()
    tr = p.mean_trajectory()
    assert isinstance(tr, pm.Trajectory) and isinstance(tr, ProMPMean)
    t = np.linspace(0.05, 0.9, 30) * p.duration
    h = 1e-6
    fd = (tr.position(t + h) - tr.position(t - h)) / (2 * h)
    assert np.allclose(tr.velocity(t), fd, atol=1e-5)
    fd2 = (tr.velocity(t + h) - tr.velocity(t - h)) / (2 * h)
    assert np.allclose(tr.acceleration(t), fd2, atol=1e-3)
    # it is a virtual trajectory like any other
    z = pm.eda.TaskImpedance(500, 50, virtual=tr)
    assert z.virtual is tr


def test_covariance_is_symmetric_psd_and_matches_std():
    p = _fitted()
    c = p.covariance(np.linspace(0, p.duration, 20))
    assert np.allclose(c, np.swapaxes(c, 1, 2))
    assert np.linalg.eigvalsh(c).min() > -1e-12
    assert np.allclose(np.sqrt(np.diagonal(c, axis1=1, axis2=2)),
                       p.std(np.linspace(0, p.duration, 20)))
    assert np.all(p.std(0.3, noise=True) >= p.std(0.3))


def test_file_round_trip(tmp_path):
    p = _fitted().condition(0.5, position=[1, np.nan, np.nan], std=0.01)  # 2, 3: no spread
    f = tmp_path / "reach.promp.npz"
    p.save(f)
    q = ProMP.load(f)
    assert (q.n_dims, q.n_basis, q.duration, q.basis.width) == (
        p.n_dims, p.n_basis, p.duration, p.basis.width)
    assert np.array_equal(q.weight_mean, p.weight_mean)
    assert np.array_equal(q.weight_covariance, p.weight_covariance)
    assert np.array_equal(q.noise, p.noise)


def test_corrupt_files_raise_file_format_error(tmp_path):
    p = _fitted()
    f = tmp_path / "p.npz"
    p.save(f)
    data = f.read_bytes()
    (tmp_path / "cut.npz").write_bytes(data[: len(data) // 2])
    with pytest.raises(FileFormatError):
        ProMP.load(tmp_path / "cut.npz")
    (tmp_path / "junk.npz").write_bytes(b"not a zip file at all")
    with pytest.raises(FileFormatError):
        ProMP.load(tmp_path / "junk.npz")
    atomic_savez(tmp_path / "other.npz", "primitives.Record", 1, {"t": np.zeros(3)})
    with pytest.raises(FileFormatError, match="not a primitives.ProMP"):
        ProMP.load(tmp_path / "other.npz")
    meta = {"n_dims": 3, "n_basis": 12, "width": 1.5, "offset": "none", "duration": 1.0}
    atomic_savez(tmp_path / "bad.npz", "primitives.ProMP", 1,
                 {"mean": np.zeros(36), "covariance": np.eye(35), "noise": np.zeros(3)}, meta)
    with pytest.raises(FileFormatError, match="invalid ProMP"):
        ProMP.load(tmp_path / "bad.npz")
    atomic_savez(tmp_path / "nometa.npz", "primitives.ProMP", 1,
                 {"mean": np.zeros(36), "covariance": np.eye(36), "noise": np.zeros(3)})
    with pytest.raises(FileFormatError, match="invalid ProMP"):
        ProMP.load(tmp_path / "nometa.npz")
    with zipfile.ZipFile(f) as z:
        assert all(n.endswith(".npy") for n in z.namelist())  # plain arrays, nothing pickled


@pytest.mark.parametrize("kw, err, match", [
    ({"n_dims": 0}, InvalidParameterError, "n_dims"),
    ({"n_dims": 2, "mean": np.zeros(3)}, ShapeError, "mean"),
    ({"n_dims": 1, "n_basis": 3, "covariance": [[1, 2, 0], [0, 1, 0], [0, 0, 1]]},
     InvalidParameterError, "symmetric"),
    ({"n_dims": 1, "duration": -1.0}, InvalidParameterError, "duration"),
    ({"n_dims": 1, "noise": [-1.0]}, InvalidParameterError, "noise"),
])
def test_bad_construction(kw, err, match):
    with pytest.raises(err, match=match):
        ProMP(**kw)


def test_bad_times_and_counts():
    p = _fitted()
    with pytest.raises(InvalidParameterError, match="finite"):
        p.mean(np.nan)
    with pytest.raises(ShapeError, match="1-D"):
        p.std(np.zeros((2, 2)))
    with pytest.raises(InvalidParameterError, match="positive integer"):
        p.sample(0, [0.0, 1.0])
