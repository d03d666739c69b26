"""Old names that keep working for one release, with a :class:`DeprecationWarning`.

Two kinds of old name are served:

- module paths that moved (``spindle_dyn.bearing`` is now ``spindle_dyn.bearings.angular_contact``):
  :func:`alias_modules` registers them with the import system, so ``import spindle_dyn.bearing``
  and ``from spindle_dyn.bearing import AngularContactBearing`` still work and warn once;
- attributes and keyword names that were renamed: :func:`renamed_attribute` is a read-only
  property that warns and returns the new attribute.

This module imports nothing from the project, so any layer can use it.
"""

from __future__ import annotations

import importlib
import importlib.abc
import importlib.util
import sys
import warnings

#: Release in which the deprecated names are removed.
REMOVED_IN = "0.3"

_ALIASES: dict[str, str] = {}


def _warn(old: str, new: str, stacklevel: int = 3) -> None:
    warnings.warn(f"{old} is deprecated and will be removed in chatterkit {REMOVED_IN}; use {new}",
                  DeprecationWarning, stacklevel=stacklevel)


class _AliasLoader(importlib.abc.Loader):
    def __init__(self, target: str):
        self.target = target

    def create_module(self, spec):
        _warn(f"module {spec.name}", f"module {self.target}", stacklevel=6)
        return importlib.import_module(self.target)

    def exec_module(self, module):  # the target module is already executed
        return None


class _AliasFinder(importlib.abc.MetaPathFinder):
    def find_spec(self, fullname, path=None, target=None):
        new = _ALIASES.get(fullname)
        if new is None:
            return None
        return importlib.util.spec_from_loader(fullname, _AliasLoader(new))


_FINDER = _AliasFinder()


def alias_modules(package: str, table: dict[str, str]):
    """Serve old submodule paths of ``package`` from their new modules.

    Parameters
    ----------
    package : str
        The package whose old submodules moved (``"spindle_dyn"``).
    table : dict of str to str
        Old submodule name (``"bearing"``) to the new module's full name
        (``"spindle_dyn.bearings.angular_contact"``).

    Returns
    -------
    callable
        A module-level ``__getattr__`` for the package, so that ``package.old`` (attribute
        access, without an import statement) also finds the new module, with a warning.
    """
    for old, new in table.items():
        _ALIASES[f"{package}.{old}"] = new
    if _FINDER not in sys.meta_path:
        sys.meta_path.append(_FINDER)

    def __getattr__(name):
        if name in table:
            _warn(f"{package}.{name}", table[name])
            return importlib.import_module(table[name])
        raise AttributeError(f"module {package!r} has no attribute {name!r}")

    return __getattr__


def renamed_attribute(new: str, old: str, owner: str):
    """A read-only property ``old`` that warns and returns attribute ``new``.

    Parameters
    ----------
    new : str
        The attribute's current name.
    old : str
        The name users may still hold.
    owner : str
        Class name, for the message.

    Returns
    -------
    property
    """

    def getter(self):
        _warn(f"{owner}.{old}", f"{owner}.{new}")
        return getattr(self, new)

    return property(getter, doc=f"Deprecated alias of :attr:`{new}` (removed in {REMOVED_IN}).")
