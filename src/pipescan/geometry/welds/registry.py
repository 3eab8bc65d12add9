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

A weld type of another package reaches the ``pipescan`` command through an entry point of the
group ``pipescan.welds`` naming the module that defines it; in that package's
``pyproject.toml``::

    [project.entry-points."pipescan.welds"]
    mitre = "mypackage.mitre"

:func:`load_weld_plugins` imports those modules, which register their types as they are
imported.
"""

from __future__ import annotations

import dataclasses
import importlib
from importlib import metadata
from typing import TypeVar

from pipescan.errors import InputError
from pipescan.geometry.welds.base import Weld

__all__ = ["PLUGIN_GROUP", "WELD_TYPES", "load_weld_plugins", "register_weld"]

#: The entry-point group under which installed packages name their weld modules.
PLUGIN_GROUP = "pipescan.welds"
_plugins_loaded = False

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


def load_weld_plugins() -> tuple[str, ...]:
    """Import the weld modules that installed packages name under :data:`PLUGIN_GROUP`.

    Each module registers its weld types as it is imported. The entry points are read once per
    process; later calls return at once.

    Returns
    -------
    tuple of str
        The names of the entry points loaded by this call.

    Raises
    ------
    InputError
        A plug-in module that cannot be imported (named, with the cause).
    """
    global _plugins_loaded
    if _plugins_loaded:
        return ()
    _plugins_loaded = True
    loaded = []
    for entry in metadata.entry_points(group=PLUGIN_GROUP):
        try:
            importlib.import_module(entry.value.split(":", 1)[0])
        except Exception as exc:  # noqa: BLE001 - any failure of a plug-in is reported as one line
            raise InputError(
                f"weld plug-in {entry.name!r} ({entry.value}) failed to load: "
                f"{type(exc).__name__}: {exc}"
            ) from None
        loaded.append(entry.name)
    return tuple(loaded)
