"""Curve CSVs are written to a temporary name and renamed (issue 16): an error mid-write
leaves the previous curve intact and no temporary file behind."""

import numpy as np
import pytest

from micro.compress import CompressionCurve


def curve(n, scale=1.0):
    a = np.linspace(1.47, 1.0, n)
    p = scale * 1e8 * (1.47 - a)
    stress = np.repeat(-p[:, None], 6, axis=1) * np.array([1, 1, 1, 0, 0, 0])
    return CompressionCurve(a, p, stress, np.full(n, 8.0), np.zeros(n), np.zeros(n),
                            np.zeros(n, dtype=np.int64), {"backend": "numba"})


def test_an_error_mid_write_keeps_the_previous_curve(tmp_path, monkeypatch):
    path = tmp_path / "c.csv"
    curve(5).to_csv(path)
    before = path.read_bytes()
    bad = curve(7, 2.0)

    def broken(self):
        raise OSError(28, "No space left on device")

    monkeypatch.setattr(CompressionCurve, "lateral_ratio", broken)  # after the header
    with pytest.raises(OSError):
        bad.to_csv(path)
    assert path.read_bytes() == before
    assert [p.name for p in tmp_path.iterdir()] == ["c.csv"]


def test_a_curve_written_twice_reads_back_the_second(tmp_path):
    path = tmp_path / "c.csv"
    curve(5).to_csv(path)
    curve(7, 2.0).to_csv(path)
    back = CompressionCurve.read_csv(path)
    assert len(back) == 7 and back.pressure[-1] == pytest.approx(2.0 * 1e8 * 0.47)
    assert [p.name for p in tmp_path.iterdir()] == ["c.csv"]
