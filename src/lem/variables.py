"""What one row of the result contract is: a variable (name, dims, units, long name, the runs
that have it) or an attribute. lem.result holds the table; the element families and the
loadings (lem.elements, lem.loading) declare their own rows with these."""

from __future__ import annotations

from dataclasses import dataclass, field


@dataclass(frozen=True)
class Variable:
    name: str
    dims: tuple  # () for a scalar
    units: str
    long_name: str
    has: str  # the runs that have it: a key of lem.post.quantities.APPLIES
    extra: dict = field(default_factory=dict)  # further attrs (flag_values, flag_meanings)
    coord: bool = False  # a coordinate of the Dataset


@dataclass(frozen=True)
class Attribute:
    name: str
    meaning: str
    has: str = "all"
