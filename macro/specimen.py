"""Composed per-element update of the porous Ni/Al specimen (placeholder, filled below)."""

from numba import njit


@njit(cache=True)
def specimen_update(params, state, F11, F22, F33, dt):
    """(s11, s22, s33, c) of the specimen; not yet composed."""
    raise NotImplementedError("macro.specimen.specimen_update: porous kernels not integrated")
