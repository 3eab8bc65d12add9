"""The weld types by their type word (``Weld.weld_type``): one registry, filled by a decorator.

A weld type registers itself where it is defined::

    @register_weld
    @dataclass(frozen=True)
    class MitreWeld(Weld):
        weld_type: ClassVar[str] = "mitre"
        ...

after which :data:`WELD_TYPES` maps ``"mitre"`` to the class. The weld's parameters are its
dataclass fields with their defaults (``dataclasses.fields(cls)``), the owner named in its
errors is the class name.
"""

from __future__ import annotations

import dataclasses
from typing import TypeVar

from pipescan.errors import InputError
from pipescan.geometry.welds.base import Weld

__all__ = ["WELD_TYPES", "register_weld"]

#: The weld classes by their type word (``Weld.weld_type``), in the order they were registered.
WELD_TYPES: dict[str, type[Weld]] = {}

W = TypeVar("W", bound=type[Weld])


def register_weld(cls: W) -> W:
    """Class decorator: add a weld type to :data:`WELD_TYPES` under ``cls.weld_type``.

    Raises
    ------
    InputError
        ``cls`` is not a dataclass subclass of :class:`Weld` with a ``weld_type`` word and at
        least one side, or its word is taken by another class.
    """
    if not (isinstance(cls, type) and issubclass(cls, Weld) and dataclasses.is_dataclass(cls)):
        raise InputError(f"register_weld needs a dataclass subclass of Weld, got {cls!r}")
    word = cls.__dict__.get("weld_type")
    if not isinstance(word, str) or not word:
        raise InputError(f"{cls.__name__} needs a class attribute weld_type, a non-empty str")
    sides = next((vars(k)["sides"] for k in cls.__mro__ if "sides" in vars(k)), None)
    if not isinstance(sides, tuple) or not sides:
        raise InputError(f"{cls.__name__} needs a class attribute sides, a tuple of Side")
    taken = WELD_TYPES.get(word)
    if taken is not None and taken is not cls:
        raise InputError(f"weld type {word!r} is already registered by {taken.__name__}")
    WELD_TYPES[word] = cls
    return cls
