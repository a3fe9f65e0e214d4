import numpy as np
import pytest

from primitives.demonstrations import lasa, lasa_shapes, read_csv
from primitives.errors import FileFormatError, UnknownNameError


def test_csv_with_header_and_named_columns(tmp_path):
    f = tmp_path / "reach.csv"
    f.write_text("# recorded by a tracker\ntime_ms,x,y,z\n"
                 "0,0,1,2\n10,0.1,1.1,2.1\n25,0.2,1.3,2.5\n")
    d = read_csv(f, time="time_ms", columns=["z", "x"], time_scale=1e-3)
    assert np.allclose(d.times, [0.0, 0.01, 0.025])
    assert np.allclose(d.positions, [[2, 0], [2.1, 0.1], [2.5, 0.2]])
    assert d.name == "reach"


@pytest.mark.parametrize("sep", [",", ";", "\t", "  "])
def test_csv_without_header_any_delimiter(tmp_path, sep):
    f = tmp_path / "d.txt"
    f.write_text("\n".join(sep.join(str(v) for v in row) for row in [[0, 1, 2], [1, 3, 4]]))
    d = read_csv(f)
    assert np.allclose(d.times, [0, 1]) and np.allclose(d.positions, [[1, 2], [3, 4]])


@pytest.mark.parametrize("text, match", [
    ("", "no data rows"),
    ("t,x\n0,1\n", "at least 2 data rows"),
    ("t,x\n0,1\n1,2,3\n", "line 3 has 3 fields; expected 2"),
    ("t,x\n0,1\n1,abc\n", r"line 3, column 'x': 'abc' is not a number"),
    ("t,x\n0,1\n0,2\n", "times must be strictly increasing"),
    ("0\n1\n", "no value column"),
])
def test_bad_csv_files(tmp_path, text, match):
    f = tmp_path / "bad.csv"
    f.write_text(text)
    with pytest.raises(FileFormatError, match=match):
        read_csv(f)


def test_csv_unknown_column_lists_the_header(tmp_path):
    f = tmp_path / "d.csv"
    f.write_text("t,x\n0,1\n1,2\n")
    with pytest.raises(UnknownNameError, match=r"available: \['t', 'x'\]"):
        read_csv(f, columns=["y"])
    with pytest.raises(FileNotFoundError):
        read_csv(tmp_path / "missing.csv")


def test_lasa_demonstrations():
    assert len(lasa_shapes()) == 30 and "CShape" in lasa_shapes()
    demos = lasa("CShape")
    assert len(demos) == 7
    for d in demos:
        assert d.positions.shape == (1000, 2)
        assert np.linalg.norm(d.goal) < 1e-3            # every shape ends at the origin
        assert 0.05 < d.excursion() < 0.5               # drawn on a tablet: centimetres, in m
        # the recorded velocities are the derivative of the recorded positions (units agree)
        v = np.gradient(d.positions, d.times, axis=0)
        assert np.median(np.abs(v - d.velocities)) < 0.05 * np.abs(d.velocities).max()
    mm = lasa("CShape", units="mm")
    assert np.allclose(mm[0].positions, 1e3 * demos[0].positions)


def test_lasa_unknown_shape_lists_the_shapes():
    with pytest.raises(UnknownNameError, match="Angle"):
        lasa("Circle")
