"""Equations of state: Born-Meyer cold curve, cold mixtures, porous Hugoniot, Mie-Gruneisen."""
