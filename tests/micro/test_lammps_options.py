"""The LAMMPS backend's option and script containers (no LAMMPS needed)."""

import numpy as np
import pytest

from micro.lammps import LammpsOptions, lammps_options
from micro.lammps_script import ScriptSpec, compression_script, granular_mdr_commands


def test_options_are_validated_and_unknown_names_are_refused():
    assert lammps_options(table_points=2000).table_points == 2000
    for bad in (dict(dmax_rel=0.0), dict(skin_rel=2.0), dict(max_retries=0),
                dict(minimizer="newton"), dict(table_points=5), dict(table_style="cubic"),
                dict(mdr_yield=-1.0), dict(mdr_psi_b=1.5), dict(ramp_steps=-1)):
        with pytest.raises(ValueError, match=next(iter(bad))):
            LammpsOptions(**bad)
    with pytest.raises(ValueError, match="max_retry"):
        lammps_options(max_retry=3)


def test_mdr_script_has_newton_off_dynamic_radii_and_deform_ramps():
    spec = ScriptSpec(data_file="d", results_file="r",
                      pair_commands=tuple(granular_mdr_commands(2e11, 0.3, 5e8, 0.5)),
                      box_lengths=np.array([[1.0, 1.0, 1.0], [0.99, 1.0, 1.0]]), n_load=2,
                      skin=0.1, force_tol_rel=1e-6, force_floor=1e-12, dmax=0.01, max_iter=10,
                      relax="damped", timestep=1e-9, damp_steps=10, viscous=1.0,
                      newton=False, atom_style="sphere 1", ramp_steps=50)
    text = compression_script(spec)
    assert "newton off" in text and "atom_style sphere 1" in text
    assert "pair_coeff * * mdr 200000000000.0 0.3 500000000.0 0.0 0.5 0.0 damping mdr 1" in text
    assert ("fix ramp all deform 1 x final 0.0 0.99 y final 0.0 1.0 z final 0.0 1.0 remap x "
            "units box") in text and "run 50 post no" in text and "change_box" not in text
