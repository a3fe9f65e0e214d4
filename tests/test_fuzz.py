"""Fuzzing: random and extreme parameters give finite values or our error, never NaN or a crash.

The loaders are fuzzed with random bytes, truncations, changed bytes and zip files of npy
entries with random declared shapes and dtypes: FileFormatError every time, never another
exception, and never an allocation much larger than the file.

NumPy warnings are errors in this suite (``filterwarnings`` in pyproject.toml), so an overflow
or an invalid operation inside the library fails these tests as well.
"""

from __future__ import annotations

import io
import tempfile
import tracemalloc
import zipfile
from pathlib import Path

import numpy as np
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

import primitives as pm
from primitives import dmp, eda
from primitives.errors import FileFormatError, PrimitivesError

SETTINGS = settings(max_examples=60, deadline=None,
                    suppress_health_check=[HealthCheck.too_slow])
log_uniform = st.floats(min_value=-6, max_value=6).map(lambda e: 10.0**e)
ARM = pm.robots.load("planar2")


def _finite_or_ours(call) -> object:
    try:
        out = call()
    except PrimitivesError:
        return None
    arrays = [out] if isinstance(out, np.ndarray) else [
        getattr(out, name) for name in ("positions", "velocities", "accelerations")
        if hasattr(out, name)]
    for a in arrays:
        assert np.all(np.isfinite(a)), "a non-finite value escaped"
    return out


@SETTINGS
@given(n_dims=st.integers(1, 3), n_basis=st.integers(1, 60), samples=st.integers(2, 150),
       alpha_z=log_uniform, alpha_s=log_uniform, duration=log_uniform, scale=log_uniform,
       method=st.sampled_from(["lstsq", "lwr"]), seed=st.integers(0, 2**16),
       same_goal=st.booleans())
def test_discrete_fit_and_rollout_are_finite_or_refused(n_dims, n_basis, samples, alpha_z,
                                                        alpha_s, duration, scale, method, seed,
                                                        same_goal) -> None:
    rng = np.random.default_rng(seed)
    t = np.linspace(0.0, duration, samples)
    y = np.cumsum(rng.standard_normal((samples, n_dims)), axis=0) * scale
    if same_goal:
        y[-1] = y[0]
    model = _finite_or_ours(lambda: dmp.DMP.discrete(n_dims=n_dims, n_basis=n_basis,
                                                     alpha_z=alpha_z, alpha_s=alpha_s))
    if model is None:
        return
    fitted = _finite_or_ours(lambda: model.fit(t, y, method=method))
    if fitted is None:
        return
    assert np.all(np.isfinite(fitted.weights))
    times = np.linspace(0.0, 2 * duration, 200)
    _finite_or_ours(lambda: fitted.rollout(times, tau=duration * rng.uniform(0.1, 10)))
    _finite_or_ours(lambda: fitted.rollout(times, goal=y[-1] + scale * rng.standard_normal(n_dims)))


@SETTINGS
@given(n_basis=st.integers(1, 60), width=log_uniform, period=log_uniform, scale=log_uniform,
       seed=st.integers(0, 2**16))
def test_rhythmic_fit_and_rollout_are_finite_or_refused(n_basis, width, period, scale,
                                                        seed) -> None:
    rng = np.random.default_rng(seed)
    t = np.linspace(0.0, period, 64)
    phase = 2 * np.pi * t / period
    y = scale * (np.sin(phase) + 0.3 * rng.standard_normal() * np.cos(2 * phase))[:, None]
    model = _finite_or_ours(lambda: dmp.DMP.rhythmic(n_dims=1, n_basis=n_basis, widths=width))
    if model is None:
        return
    fitted = _finite_or_ours(lambda: model.fit(t, y, period=period))
    if fitted is not None:
        _finite_or_ours(lambda: fitted.rollout(np.linspace(0, 3 * period, 300)))


@SETTINGS
@given(k=log_uniform, b=log_uniform, k2=log_uniform, n=st.integers(1, 8),
       q=st.lists(st.floats(-10, 10), min_size=2, max_size=2),
       dq=st.lists(st.floats(-1e3, 1e3), min_size=2, max_size=2),
       weight=st.floats(-1e6, 1e6), obstacle_offset=st.floats(0, 1e-3))
def test_impedance_algebra_is_finite_or_refused(k, b, k2, n, q, dq, weight,
                                                obstacle_offset) -> None:
    model = ARM.model
    model.update(q, dq)
    p = model.frame_position("ee")
    virtual = eda.Submovement(start=p, goal=p + [0.3, -0.2, 0.0], duration=1.0)
    Z = (eda.TaskImpedance(k, b, virtual=virtual)
         + weight * eda.JointImpedance(k2, b, virtual=q)
         + eda.Repeller(p + [obstacle_offset, 0, 0], k=k2, n=n)   # at or next to the tip
         + eda.JointDamping(b))
    for t in (0.0, 0.5, 2.0):
        tau = _finite_or_ours(lambda t=t: Z.torque(model, t))
        if tau is not None:
            assert tau.shape == (2,)
    bound = _finite_or_ours(lambda: Z.bind(model, np.arange(5) * 1e-3))
    if bound is not None:
        _finite_or_ours(lambda: bound.torque(2, 2e-3))
    limited = eda.EnergyLimited(eda.TaskImpedance(k, b, virtual=virtual), max_energy=k2)
    _finite_or_ours(lambda: limited.torque(model, 0.5))


# --- loaders: random bytes, truncations and valid-looking headers ---------------------------

_T = np.linspace(0.0, 1.0, 30)
_DMP_FILE = dmp.DMP.discrete(n_dims=2, n_basis=8).fit(_T, np.c_[_T, _T**2])
_LOADERS = {"DMP": dmp.DMP.load, "QuaternionDMP": dmp.QuaternionDMP.load,
            "Record": pm.Record.load}
LOADER_SETTINGS = settings(max_examples=80, deadline=None,
                           suppress_health_check=[HealthCheck.too_slow])


def _valid_files() -> dict[str, bytes]:
    with tempfile.TemporaryDirectory() as d:
        run = ARM.simulation().run(eda.JointImpedance(10, 1, virtual=[0.2, 0.1]), duration=0.02)
        return {"DMP": _DMP_FILE.save(Path(d) / "a.npz").read_bytes(),
                "QuaternionDMP": dmp.QuaternionDMP.discrete(n_basis=5).save(
                    Path(d) / "q.npz").read_bytes(),
                "Record": run.save(Path(d) / "r.npz").read_bytes()}


VALID = _valid_files()


def _load_refused_or_valid(loader: str, data: bytes, *, may_load: bool) -> object:
    """Write ``data``, load it: FileFormatError (or, if allowed, a value), little memory."""
    out = None
    with tempfile.TemporaryDirectory() as d:
        path = Path(d) / "f.npz"
        path.write_bytes(data)
        tracemalloc.start()
        try:
            try:
                out = _LOADERS[loader](path)
            except FileFormatError:
                pass
            else:
                assert may_load, "a damaged file was loaded"
            peak = tracemalloc.get_traced_memory()[1]
        finally:
            tracemalloc.stop()
    assert peak < 2_000_000 + 50 * len(data), f"{peak} bytes allocated for {len(data)}"
    return out


@LOADER_SETTINGS
@given(loader=st.sampled_from(sorted(_LOADERS)), data=st.binary(max_size=3000),
       zip_magic=st.booleans())
def test_random_bytes_are_refused(loader: str, data: bytes, zip_magic: bool) -> None:
    if zip_magic:   # look like a zip (or an npy) to get past the first check
        data = (b"PK\x03\x04" if len(data) % 2 else b"\x93NUMPY") + data
    _load_refused_or_valid(loader, data, may_load=False)


@LOADER_SETTINGS
@given(loader=st.sampled_from(sorted(_LOADERS)), cut=st.floats(0.0, 1.0, exclude_max=True))
def test_truncated_files_are_refused(loader: str, cut: float) -> None:
    data = VALID[loader]
    _load_refused_or_valid(loader, data[: int(cut * len(data))], may_load=False)


@LOADER_SETTINGS
@given(loader=st.sampled_from(sorted(_LOADERS)), where=st.floats(0.0, 1.0, exclude_max=True),
       value=st.integers(0, 255))
def test_files_with_a_changed_byte_are_refused_or_read_consistently(loader: str, where: float,
                                                                    value: int) -> None:
    data = bytearray(VALID[loader])
    data[int(where * len(data))] = value
    # a byte in a zip header's padding or a name's case may change nothing that is checked
    _load_refused_or_valid(loader, bytes(data), may_load=True)


_DESCRS = ["<f8", "<i8", "|b1", "<U8", "<c16", "|O", "V8", ">f4", "<f2", "|S3", "<M8[s]"]
_dims = st.one_of(st.integers(0, 5), st.integers(10**6, 10**13))
_shapes = st.lists(_dims, max_size=3).map(tuple)


@st.composite
def _entries(draw: st.DrawFn, loader: str) -> bytes:
    names = {"DMP": ["weights", "centers", "widths", "kind", "tau", "alpha_z", "start_position"],
             "QuaternionDMP": ["weights", "centers", "widths", "start_orientation"],
             "Record": ["t", "q", "dq", "tau", "frame:ee", "signal:lambda", "rotation:ee"]}
    kind = {"DMP": "primitives.DMP", "QuaternionDMP": "primitives.QuaternionDMP",
            "Record": "primitives.Record"}
    with zipfile.ZipFile(io.BytesIO(VALID[loader])) as zf:
        real_kind = str(np.load(io.BytesIO(zf.read("format.npy"))))
    buf = io.BytesIO()
    with zipfile.ZipFile(buf, "w") as zf:
        header = {"format": np.array(draw(st.sampled_from([real_kind, kind[loader], "x"]))),
                  "version": draw(st.sampled_from([np.array(1), np.array(1.0), np.array("1"),
                                                   np.array([1]), np.array(2)])),
                  "meta": np.array(draw(st.sampled_from(["{}", "[]", "1", "{", '{"a": 1}'])))}
        for key, value in header.items():
            if draw(st.booleans()) or key == "format":
                b = io.BytesIO()
                np.lib.format.write_array(b, value)
                zf.writestr(f"{key}.npy", b.getvalue())
        for name in draw(st.lists(st.sampled_from(names[loader]), max_size=6, unique=True)):
            shape = draw(_shapes)
            h = io.BytesIO()
            np.lib.format.write_array_header_1_0(
                h, {"descr": draw(st.sampled_from(_DESCRS)), "fortran_order": draw(st.booleans()),
                    "shape": shape})
            body = draw(st.binary(max_size=200))
            zf.writestr(f"{name}.npy", h.getvalue() + body)
    return buf.getvalue()


@LOADER_SETTINGS
@given(data=st.data(), loader=st.sampled_from(sorted(_LOADERS)))
def test_valid_looking_headers_declaring_anything_are_refused(data: st.DataObject,
                                                              loader: str) -> None:
    out = _load_refused_or_valid(loader, data.draw(_entries(loader)), may_load=True)
    if out is not None:  # only a complete, consistent file may load (e.g. an empty record)
        assert isinstance(out, pm.Record)
        assert out.q.shape == out.dq.shape == out.tau.shape == (len(out.t), out.q.shape[1])
