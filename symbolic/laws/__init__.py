"""The built-in control laws: one file each, one registry line each (:data:`REGISTRY`).

A law is a :class:`symbolic.law.Law` (parameter table, fractional channels, state, CasADi
functions over any robot); ``docs/contributing-laws.md`` says how to add one.
"""
from __future__ import annotations

import importlib

#: name -> module (in symbolic/laws/) that defines LAW.  One line per law.
REGISTRY = {
    "foptsmc": "foptsmc",
    "baseline": "baseline",
    "computed_torque": "computed_torque",
}


def names() -> tuple[str, ...]:
    return tuple(REGISTRY)


def get(name: str):
    """The built-in :class:`~symbolic.law.Law` called ``name``."""
    if name not in REGISTRY:
        raise KeyError(f"no built-in law {name!r}; the laws are {', '.join(REGISTRY)}")
    from ..law import module_source
    module = importlib.import_module(f"{__name__}.{REGISTRY[name]}")
    law = module.LAW
    if not law.source:
        import dataclasses
        law = dataclasses.replace(law, source=module_source(module))
    return law


def all_laws():
    return tuple(get(name) for name in REGISTRY)
