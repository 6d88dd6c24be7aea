"""The registries of element families and failure criteria: ``element.type`` and
``element.criterion`` name their entries. ``lem.elements`` fills them (``register_family``,
``register_criterion``) with the built-in ones; a new family or criterion is one module and one
such line, from inside or outside the package."""

from __future__ import annotations

FAMILIES: dict = {}  # element.type -> ElementModel subclass
CRITERIA: dict = {}  # element.criterion -> Criterion subclass


def criteria_of(family: str) -> list[str]:
    """The criteria a family may take, in registry order."""
    return [name for name, cls in CRITERIA.items() if family in cls.families]
