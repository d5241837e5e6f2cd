"""Materials: ``rockfrag.Material`` (the core's one table of constants, spec §3, §8).

``Material(density, young_modulus, poisson_ratio, friction, restitution, stiffness_scale=1.0)``
in SI units (kg/m³, Pa, -, -, -, -); ``Material.ore()`` is the low-grade porphyry copper ore and
``Material.steel()`` the steel of the spec. A value outside its range raises ``ValueError``
naming the field, its value and the allowed range. ``m.replace(stiffness_scale=0.1)`` returns a
changed copy, ``m.as_dict()`` the constants.
"""
from __future__ import annotations

from rockfrag._core import Material


def material_from_dict(constants: dict) -> Material:
    """The material whose ``as_dict()`` is ``constants`` (breakage constants: those of the ore)."""
    fields = {k: v for k, v in constants.items() if k != "breakage"}
    if constants.get("breakage"):
        return Material.ore().replace(**fields)
    return Material(**fields)


__all__ = ["Material", "material_from_dict"]
