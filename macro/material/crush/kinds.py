"""Kind codes of crush curves (RVE laws p(alpha)) as the numba kernels see them.

A crush curve reaches the kernels as ``(kind, params)``: an int64 code from this
module and a contiguous float64 parameter array whose layout the kind defines
(see ``docs/architecture.md``).
"""

CH_MU_S = 0
"""Carroll-Holt params slot: matrix shear modulus mu_s [Pa]."""
CH_Y = 1
"""Carroll-Holt params slot: matrix yield stress Y [Pa]."""
CH_ALPHA0 = 2
"""Carroll-Holt params slot: initial distension alpha0 [-]."""
CH_N_PARAMS = 3
"""(CH_ALPHA0 is the slot of alpha0 in the learned laws' header too, so every law's alpha0
is params[2]: macro.material.crush.learned.LEARNED_ALPHA0.)"""

KIND_CH_SIMPLE = 0
"""Carroll-Holt, simplified inversion (paper Eqs. 26-27); params [mu_s, Y, alpha0]."""
KIND_CH_FULL = 1
"""Carroll-Holt, full three-branch static pore collapse (Eqs. 23-25); params [mu_s, Y, alpha0]."""
KIND_TABLE = 2
"""Monotone piecewise-cubic table (macro/material/crush/learned.py)."""
KIND_CHEBYSHEV = 3
"""Chebyshev series on the law's domain (macro/material/crush/learned.py)."""
KIND_POLYNOMIAL = 4
"""Monomial polynomial p = sum c_i alpha^i, paper Eq. 64 (macro/material/crush/learned.py)."""

KIND_HERRMANN = 5
"""Herrmann's (1969) p-alpha crush curve, power n (quadratic by default): params
[Pe, Ps, alpha0, n] (macro/material/crush/herrmann.py)."""
KIND_JUTZI = 6
"""Jutzi, Benz & Michel's (2008) p-alpha (Spheral's PalphaPorosity): elastic branch below
Pe, two-term power law to Ps (macro/material/crush/jutzi.py)."""
KIND_EPS_ALPHA = 7
"""Wuennemann-Collins epsilon-alpha: alpha as a function of the volumetric strain; a
porosity *model* with its own update (macro/material/porosity/strain.py)."""
KIND_CH_DYNAMIC = 8
"""Dynamic Carroll-Holt pore collapse (micro-inertia and matrix viscosity): a porosity
*model*, an ODE for alpha per element (macro/material/porosity/dynamic.py); its static
curve is the Carroll-Holt law in its params slots 0-2."""
KIND_MODEL_FIRST = 7
"""Kinds >= KIND_MODEL_FIRST are porosity models with their own update path
(``macro.material.porosity.models``) instead of Algorithm 1's static loading solve."""

KIND_NAMES = {
    KIND_CH_SIMPLE: "ch_simple",
    KIND_CH_FULL: "ch_full",
    KIND_TABLE: "table",
    KIND_CHEBYSHEV: "chebyshev",
    KIND_POLYNOMIAL: "polynomial",
    KIND_HERRMANN: "herrmann",
    KIND_JUTZI: "jutzi",
    KIND_EPS_ALPHA: "epsilon_alpha",
    KIND_CH_DYNAMIC: "ch_dynamic",
}
