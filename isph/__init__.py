"""ISPH: an incompressible SPH solver for waves overtopping coastal structures.

The package reads like the method (see the README's map of modules): a scene file
becomes particles, the time loop applies the physics terms the scene declares, solves
the pressure Poisson equation and updates the particles, and the writers stream the
results to netCDF.
"""

__version__ = "0.1.0"
