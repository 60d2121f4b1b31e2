"""Kind codes of the contact laws and the layout of their parameter array.

Shared by the laws (:mod:`micro.contact`, Python objects) and the numba kernels
(:mod:`micro.kernels`, which see a law only as ``(kind, params)``), so that neither
defines them twice.

``params = [exponent, n_materials, A_00, A_01, ..., A_(n-1)(n-1), extra...]``: exponent
is m for the similarity laws (unused otherwise), A_ij the pair prefactor (row-major
n x n matrix; docs/model/contact.md); laws with more per-pair constants append them
after the matrix (see each law's ``params``).
"""

from __future__ import annotations

__all__ = ["KIND_SIMILARITY", "KIND_HERTZ", "KIND_LINEAR", "KIND_SIMILARITY_PLASTIC",
           "KIND_NAMES", "KINDS_WITH_HISTORY", "PARAM_EXPONENT", "PARAM_N_MATERIALS",
           "PARAM_PREFACTOR"]

#: similarity law F = K(m) kappa_ij D*^2 (delta/D*)^(1 + 1/(2m)) (paper Eq. 32)
KIND_SIMILARITY = 0
#: Hertz F = 4/3 E*_ij sqrt(R*) delta^(3/2)
KIND_HERTZ = 1
#: linear spring F = k_ij delta
KIND_LINEAR = 2

#: similarity law on loading, Mesarovic-Johnson elastic unloading from the largest
#: overlap (history per contact); params = [m, n, A (n x n), E* (n x n), c^2(m)]
KIND_SIMILARITY_PLASTIC = 3

KIND_NAMES = {KIND_SIMILARITY: "similarity", KIND_HERTZ: "hertz", KIND_LINEAR: "linear",
              KIND_SIMILARITY_PLASTIC: "similarity-plastic"}
#: kinds whose force depends on the contact's history (largest overlap so far)
KINDS_WITH_HISTORY = (KIND_SIMILARITY_PLASTIC,)

#: index of the exponent (m) in ``params``
PARAM_EXPONENT = 0
#: index of the number of materials n in ``params``
PARAM_N_MATERIALS = 1
#: index of A_00, the first pair prefactor, in ``params``
PARAM_PREFACTOR = 2
