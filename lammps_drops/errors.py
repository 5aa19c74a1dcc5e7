"""The one exception hierarchy of lammps-drops.

Every error the package raises on purpose derives from :class:`LammpsDropsError`,
so a caller can catch the project's errors apart from programming errors.
"""


class LammpsDropsError(Exception):
    """Base class of every lammps-drops error."""


class ScenarioError(LammpsDropsError, ValueError):
    """A scenario field has a value that is not allowed.

    The message names the field by its dotted path, the value, and what is allowed,
    e.g. ``drops[1].diameter_um = -3: must be > 0``.
    """


class EOSError(LammpsDropsError, ValueError):
    """An equation of state is ill-posed on the requested range (c^2 <= 0, dP/drho < 0)."""


class PluginError(LammpsDropsError):
    """The sph/tabeos plugin is missing, was built for another LAMMPS, or failed to load."""


class LammpsRunError(LammpsDropsError):
    """LAMMPS stopped with an error; the message carries LAMMPS's own text."""


class ReferenceRunError(LammpsDropsError):
    """The reference solver stopped: a density left the EOS range, c^2 <= 0, or a value is not finite."""


class TrajectoryError(LammpsDropsError):
    """A run folder's trajectory or results are missing or unreadable."""
