"""Element families (sec. 3) and their failure criteria (sec. 4.3), in one registry each.

``element.type`` names a family (fuses: 1 dof per node, springs: 2, beams: 3), ``element.
criterion`` a criterion of it. The driver, the solvers and the result see only the interface
of :class:`base.ElementModel` and :class:`criteria.Criterion`. A new family or criterion is a
module and one line below (or a :func:`register_family` call from outside the package).
"""

from __future__ import annotations

from ..keys import check_owned_keys
from .base import COMMON_KEYS, ElementModel
from .beam import BeamModel, shear_parameter
from .beam_particle import BeamParticle
from .criteria import Absolute, Axial, Combined, Criterion, FacetSurface
from .facet import FacetModel
from .fuse import FuseModel
from .registry import CRITERIA, FAMILIES, criteria_of
from .spring import SpringModel


def register_family(cls) -> type:
    """Make ``cls`` (an ElementModel subclass) the family ``cls.family``; its keys must not
    clash with another family's key of the same name."""
    if not (isinstance(cls, type) and issubclass(cls, ElementModel)):
        raise TypeError(f"{cls!r} is not an ElementModel subclass")
    missing = sorted(getattr(cls, "__abstractmethods__", ()))
    if missing:
        raise TypeError(f"family {cls.__name__} does not implement {', '.join(missing)}")
    for name in ("family", "help", "dofs", "length_dofs", "keys", "property_key",
                 "threshold_units", "default_criterion", "quantities", "node_variables",
                 "force_variables"):
        if not hasattr(cls, name):
            raise TypeError(f"family {cls.__name__} does not declare '{name}'")
    check_owned_keys(f"family {cls.family}", cls.keys, (*COMMON_KEYS, "criterion"),
                     {f.family: f.keys for f in FAMILIES.values() if f is not cls})
    FAMILIES[cls.family] = cls
    return cls


def register_criterion(cls) -> type:
    """Make ``cls`` (a Criterion subclass) the criterion ``cls.name`` of its ``families``."""
    if not (isinstance(cls, type) and issubclass(cls, Criterion)):
        raise TypeError(f"{cls!r} is not a Criterion subclass")
    for name in ("name", "help", "families", "keys"):
        if not hasattr(cls, name):
            raise TypeError(f"criterion {cls.__name__} does not declare '{name}'")
    CRITERIA[cls.name] = cls
    return cls


register_family(SpringModel)
register_family(BeamModel)
register_family(FuseModel)
register_family(FacetModel)

register_criterion(Axial)
register_criterion(Absolute)
register_criterion(Combined)
register_criterion(BeamParticle)
register_criterion(FacetSurface)

__all__ = ["FAMILIES", "CRITERIA", "COMMON_KEYS", "ElementModel", "Criterion", "SpringModel",
           "BeamModel", "FuseModel", "FacetModel", "FacetSurface", "BeamParticle",
           "register_family", "register_criterion", "criteria_of", "shear_parameter"]
