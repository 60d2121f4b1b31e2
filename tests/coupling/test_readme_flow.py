"""The README's own flow, `rve compress` then `rve fit`, end to end through the CLI."""

import numpy as np
import pytest

from coupling.cli import main
from coupling.fit import fit_law
from coupling.laws import load_law


@pytest.mark.parametrize("lattice,steps", [("bcc", 10), ("sc", 5)])
def test_readme_compress_then_fit_succeeds(tmp_path, capsys, lattice, steps):
    curve = tmp_path / "c.csv"
    law_file = tmp_path / "law.json"
    assert main(["compress", lattice, "--cells", "1", "--steps", str(steps),
                 "--out", str(curve)]) == 0
    rc = main(["fit", str(curve), "--kind", "chebyshev", "--order", str(min(8, steps - 1)),
               "--out", str(law_file)])
    err = capsys.readouterr().err
    assert rc == 0, err
    law = load_law(law_file)
    assert law.domain[0] == 1.0  # the last point, 1 up to round-off, is alpha = 1


def test_alpha_a_few_ulps_below_one_is_one():
    a = np.linspace(1.47, 1.0, 12)
    p = 1e8 * (1.47 - a) ** 1.2
    a[-1] = 1.0 - 2.0 * np.finfo(float).eps  # what the remap of the cell gives
    law, _ = fit_law(a, p, kind="chebyshev", order=6, alpha0=1.47)
    assert law.domain[0] == 1.0


def test_alpha_genuinely_below_one_is_refused():
    a = np.linspace(1.47, 0.999, 12)
    p = 1e8 * (1.47 - a) ** 1.2
    with pytest.raises(ValueError, match=r"alpha\[11\] = .*0\.999.* allowed >= 1"):
        fit_law(a, p, kind="chebyshev", order=6, alpha0=1.47)


def test_alpha_a_few_ulps_above_one_is_one():
    a = np.linspace(1.47, 1.0, 12)
    p = 1e8 * (1.47 - a) ** 1.2
    a[-1] = 1.0 + 2.0 * np.finfo(float).eps
    law, _ = fit_law(a, p, kind="chebyshev", order=6, alpha0=1.47)
    assert law.domain[0] == 1.0
