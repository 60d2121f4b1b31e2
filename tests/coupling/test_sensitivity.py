"""coupling/sensitivity.py: the Morris design maps onto scene edits in SI units, and
mu* of SALib's analysis equals the closed form for responses with known effects."""

import numpy as np
import pytest

from coupling import sensitivity as S
from macro.scene import paper_scene

FS = (S.Factor("a", "sigma_0", 60e6, 120e6), S.Factor("b", "body.specimen.eps0", 1e-4, 1e-1,
                                                       log=True))


def test_design_rows_are_scene_edits_in_range_and_on_the_log_grid():
    X = S.design(FS, trajectories=3)
    assert X.shape == (3 * (len(FS) + 1), len(FS))
    edits = S.scene_edits(X, FS)
    for e in edits:
        assert 60e6 <= e["sigma_0"] <= 120e6
        assert 1e-4 * (1 - 1e-12) <= e["body.specimen.eps0"] <= 1e-1 * (1 + 1e-12)
        lv = (np.log10(e["body.specimen.eps0"]) + 4.0) / 3.0 * (S.NUM_LEVELS - 1)
        assert lv == pytest.approx(round(lv), abs=1e-9)  # on the 4-level grid in log10
    sc = paper_scene().edit(edits[0])  # the keys are valid scene edits
    assert sc.body("specimen").material_obj.sigma_0 == edits[0]["sigma_0"]


def test_mu_star_is_the_change_over_the_whole_range_for_a_linear_response():
    X = S.design(FS, trajectories=5)
    a = X[:, 0]
    b = X[:, 1]  # log10 eps0
    Y = {"lin": 2e-8 * a + 0.0 * b, "log": 5.0 * b, "mix": a * 1e-8 * b}
    ind = S.morris_indices(X, Y, FS)
    assert ind["lin"]["a"]["mu_star"] == pytest.approx(2e-8 * 60e6)  # 1.2 over [60, 120] MPa
    assert ind["lin"]["b"]["mu_star"] == pytest.approx(0.0, abs=1e-12)
    assert ind["log"]["b"]["mu_star"] == pytest.approx(5.0 * 3.0)  # three decades
    assert ind["lin"]["a"]["sigma"] == pytest.approx(0.0, abs=1e-12)
    assert ind["mix"]["a"]["sigma"] > 0.0  # an interaction spreads the effects


def test_bad_factors_and_outputs_are_refused():
    with pytest.raises(ValueError, match="low < high"):
        S.Factor("x", "sigma_0", 2.0, 1.0)
    with pytest.raises(ValueError, match="log"):
        S.Factor("x", "sigma_0", 0.0, 1.0, log=True)
    with pytest.raises(ValueError, match="unique"):
        S.problem((FS[0], FS[0]))
    X = S.design(FS, trajectories=2)
    with pytest.raises(ValueError, match="finite"):
        S.morris_indices(X, {"y": np.full(X.shape[0], np.nan)}, FS)


def test_report_section_lists_every_output_and_factor():
    from coupling.report import sensitivity_section

    X = S.design(FS, trajectories=2)
    Y = {"d52_mm": 1e-8 * X[:, 0], "dT130_K": X[:, 1]}
    study = {"runs": 8, "trajectories": 2, "mesh": 0.5, "factors": [vars(f) for f in FS],
             "indices": S.morris_indices(X, Y, FS),
             "outputs": [{"d52_mm": a, "dT130_K": b} for a, b in zip(Y["d52_mm"], Y["dT130_K"],
                                                                     strict=True)]}
    text = "\n".join(sensitivity_section(study))
    assert "| d52_mm |" in text and "| dT130_K |" in text
    assert "a: mu*" in text and "b: mu*" in text
    assert "| d52_mm | 0.8 - 1.2 | 0.6 +- " in text  # mu* over the 60 MPa of a: 1e-8 * 6e7
