"""Particle mechanics: packings, contact laws, a numba DEM and a LAMMPS backend.

Imports neither ``macro`` nor ``coupling``.
"""
