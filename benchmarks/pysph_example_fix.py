"""The one fix both peer scripts apply to PySPH 1.0b2's ``pysph.examples.dam_break_2d``.

Its ``create_particles`` keeps the module-level mass and h of the default dx = 0.03 whatever
``--dx`` says (so at dx = 0.01 the particles are 9x too heavy and the column blows up, then
segfaults in the neighbour binning; see README.md).  Imported inside the PySPH venv only.
"""


def with_consistent_mass(db, base=None):
    """A subclass of the example's ``DamBreak2D`` (or of ``base``) whose particles get
    m = dx^2 rho0 and h = hdx dx for the dx in use."""
    base = base or db.DamBreak2D

    class Consistent(base):
        def create_particles(self):
            arrays = super().create_particles()
            m = self.dx ** 2 * db.ro
            for pa in arrays:
                pa.m[:] = m
                pa.h[:] = self.h
            return arrays

    return Consistent
