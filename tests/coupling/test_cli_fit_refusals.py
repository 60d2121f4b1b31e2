"""`rve fit` refuses an interrupted and a non-monotone curve unless asked, and reports
the max residual (issue 16)."""

import json

import numpy as np
import pytest

from coupling.cli import main
from coupling.fit import monotonicity_violation
from tests.coupling.test_cli_fit import write_curve


def edit_provenance(path, **extra):
    lines = path.read_text().splitlines()
    i = next(i for i, line in enumerate(lines) if line.startswith("# provenance:"))
    prov = json.loads(lines[i].split(":", 1)[1])
    prov.update(extra)
    lines[i] = f"# provenance: {json.dumps(prov)}"
    path.write_text("\n".join(lines) + "\n")


def bump_pressure(path, row, factor):
    """Multiply the pressure of data row ``row`` (0 = first data line) by ``factor``."""
    lines = path.read_text().splitlines()
    data = [i for i, line in enumerate(lines) if line and line[0].isdigit()]
    cells = lines[data[row]].split(",")
    cells[1] = repr(float(cells[1]) * factor)
    lines[data[row]] = ",".join(cells)
    path.write_text("\n".join(lines) + "\n")


FIT = ["fit", "{curve}", "--kind", "chebyshev", "--order", "8", "--out", "{out}"]


def run_fit(tmp_path, curve, *extra):
    out = tmp_path / "law.json"
    return main([a.format(curve=curve, out=out) for a in FIT] + list(extra)), out


@pytest.mark.parametrize("mark", [{"interrupted": True}, {"partial": True}])
def test_an_interrupted_curve_is_refused_unless_asked(tmp_path, capsys, mark):
    curve = tmp_path / "c.csv"
    write_curve(curve)
    edit_provenance(curve, **mark)
    rc, out = run_fit(tmp_path, curve)
    err = capsys.readouterr().err
    assert rc == 2 and str(curve) in err and "--allow-interrupted" in err, err
    assert not out.exists()
    rc, out = run_fit(tmp_path, curve, "--allow-interrupted")
    captured = capsys.readouterr()
    assert rc == 0 and out.exists()
    assert "warning" in captured.err and "interrupted" in captured.err


def test_a_non_monotone_curve_is_refused_unless_asked_and_the_residual_is_reported(
        tmp_path, capsys):
    curve = tmp_path / "c.csv"
    write_curve(curve)
    bump_pressure(curve, 20, 3.0)  # a bump of 3x mid-curve: p rises with alpha there
    rc, out = run_fit(tmp_path, curve)
    err = capsys.readouterr().err
    assert rc == 2 and "non-monotone" in err and "--allow-nonmonotone" in err, err
    assert not out.exists()
    rc, out = run_fit(tmp_path, curve, "--allow-nonmonotone")
    captured = capsys.readouterr()
    assert rc == 0 and out.exists()
    reported = float(captured.out.split("max relative residual:")[1].split()[0])
    assert reported > 0.3  # a monotone law cannot follow the bump
    assert "warning" in captured.err and "max relative residual" in captured.err


def test_monotonicity_violation_is_the_largest_rise_of_p_with_alpha_over_p_max():
    a = np.array([1.0, 1.1, 1.2, 1.3, 1.4])
    p = np.array([10.0, 6.0, 7.0, 2.0, 0.0])  # rises by 1 from alpha 1.1 to 1.2
    rise, where = monotonicity_violation(a[::-1], p[::-1])
    assert rise == pytest.approx(0.1) and where == 1.2
    assert monotonicity_violation(a, np.array([10.0, 6.0, 6.0, 2.0, 0.0]))[0] == 0.0
