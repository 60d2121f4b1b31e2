"""`rve fit` end to end on a curve CSV written here in the documented format."""

import json

import numpy as np
import pytest

from coupling.cli import main
from coupling.laws import ALPHA0_BCC, load_law

HEADER = ("alpha,pressure_Pa,sxx_Pa,syy_Pa,szz_Pa,syz_Pa,sxz_Pa,sxy_Pa,coordination,"
          "residual_force_N,energy_J,branch")
M = 3.0


def p_affine_bcc(alpha):
    """sqrt3 kappa (1-s)^e / s^2 (affine BCC lattice, s = (alpha/alpha0)^(1/3)) [Pa]."""
    s = (np.asarray(alpha) / ALPHA0_BCC) ** (1.0 / 3.0)
    return np.sqrt(3.0) * 530e6 * np.clip(1.0 - s, 0.0, None) ** (1.0 + 0.5 / M) / s**2


def write_curve(path, n=40):
    a_load = np.linspace(ALPHA0_BCC, 1.0, n)
    p_load = p_affine_bcc(a_load)
    a_un = np.linspace(1.0, 1.1, 5)
    p_un = np.linspace(p_load[-1], 0.0, 5)  # an unloading branch that must be ignored
    prov = {"backend": "numba", "packing": {"n": 2, "alpha0": ALPHA0_BCC},
            "contact": {"law": "SimilarityLaw", "kind": 0, "kappa": 530e6, "m": M}}
    lines = ["# micro-rve compression curve; SI units", f"# provenance: {json.dumps(prov)}",
             HEADER]
    for a, p, b in [(a, p, 0) for a, p in zip(a_load, p_load, strict=True)] + \
                   [(a, p, 1) for a, p in zip(a_un, p_un, strict=True)]:
        s = [-p, -p, -p, 0.0, 0.0, 0.0]
        lines.append(",".join(repr(float(v)) for v in [a, p, *s, 8.0, 0.0, 0.0]) + f",{b}")
    path.write_text("\n".join(lines) + "\n")
    return prov, a_load, p_load


def test_rve_fit_writes_a_law_with_provenance(tmp_path, capsys):
    curve = tmp_path / "curve.csv"
    prov, a, p = write_curve(curve)
    out = tmp_path / "law.json"
    png = tmp_path / "fit.png"
    rc = main(["fit", str(curve), "--kind", "chebyshev", "--order", "8", "--out", str(out),
               "--plot", str(png)])
    assert rc == 0
    text = capsys.readouterr().out
    assert "max relative residual" in text and "RMS relative residual" in text
    assert "condition number" in text
    law = load_law(out)
    assert law.kind_name == "chebyshev" and law.alpha0 == ALPHA0_BCC
    # alpha0 from the packing, e from the contact law's m
    assert law.provenance["fit"]["e"] == 1.0 + 0.5 / M
    assert law.provenance["curve"]["provenance"] == prov
    assert law.provenance["contact"]["m"] == M and law.provenance["backend"] == "numba"
    assert len(law.provenance["curve"]["sha256"]) == 64
    inside = a < ALPHA0_BCC
    np.testing.assert_allclose(law.pressure(a[inside]), p[inside], rtol=1e-6)
    assert png.read_bytes()[:4] == b"\x89PNG"
    reported = float(text.split("max relative residual:")[1].split()[0])
    assert reported == pytest.approx(law.provenance["fit"]["max_rel_residual"], rel=1e-6)


def test_rve_fit_table_and_bad_input(tmp_path, capsys):
    curve = tmp_path / "curve.csv"
    write_curve(curve)
    out = tmp_path / "t.json"
    assert main(["fit", str(curve), "--kind", "table", "--out", str(out)]) == 0
    law = load_law(out)
    a = np.linspace(1.0, ALPHA0_BCC, 50)[:-1]
    assert np.max(np.abs(law.alpha_of(law.pressure(a)) - a)) < 1e-10
    capsys.readouterr()
    spec = tmp_path / "spec.json"
    assert main(["fit", str(curve), "--kind", "table", "--rescale-to", repr(1 / 0.7),
                 "--out", str(spec)]) == 0
    rescaled = load_law(spec)
    assert rescaled.alpha0 == 1 / 0.7 and rescaled.provenance["rescaled"]["from_alpha0"] == law.alpha0
    r = (1 / 0.7 - 1.0) / (law.alpha0 - 1.0)
    np.testing.assert_allclose(rescaled.pressure(1.0 + (a - 1.0) * r), law.pressure(a), rtol=1e-12)
    rc = main(["fit", str(curve), "--kind", "chebyshev", "--order", "80", "--out", str(out)])
    assert rc == 2 and "order" in capsys.readouterr().err
    rc = main(["fit", str(tmp_path / "missing.csv"), "--out", str(out)])
    assert rc == 2 and "does not exist" in capsys.readouterr().err


def test_rve_fit_reads_what_compression_curve_writes(tmp_path, capsys):
    """The CSV of micro.compress.CompressionCurve.to_csv (the producer) fits the same way."""
    compress = pytest.importorskip("micro.compress")
    a = np.linspace(ALPHA0_BCC, 1.0, 30)
    p = p_affine_bcc(a)
    k = a.size
    stress = np.repeat(-p[:, None], 6, axis=1) * np.array([1, 1, 1, 0, 0, 0])
    prov = {"backend": "numba", "packing": {"alpha0": ALPHA0_BCC},
            "contact": {"law": "SimilarityLaw", "m": M}}
    curve = compress.CompressionCurve(a, p, stress, np.full(k, 8.0), np.zeros(k), np.zeros(k),
                                      np.zeros(k, dtype=np.int64), prov)
    path = tmp_path / "c.csv"
    curve.to_csv(path)
    out = tmp_path / "law.json"
    assert main(["fit", str(path), "--kind", "table", "--out", str(out)]) == 0
    law = load_law(out)
    assert law.provenance["curve"]["provenance"]["contact"]["m"] == M
    np.testing.assert_allclose(law.pressure(a), p, rtol=1e-12, atol=1e-6)
