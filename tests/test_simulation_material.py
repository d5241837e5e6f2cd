import pytest

import rockfrag


def test_presets_carry_the_spec_constants():
    ore = rockfrag.Material.ore()
    assert (ore.density, ore.young_modulus, ore.poisson_ratio) == (2930.0, 52e9, 0.25)
    assert (ore.friction, ore.restitution, ore.stiffness_scale) == (0.59, 0.38, 1.0)
    assert ore.has_breakage
    steel = rockfrag.Material.steel()
    assert (steel.density, steel.young_modulus, steel.poisson_ratio) == (7850.0, 210e9, 0.3)
    assert not steel.has_breakage


def test_constructor_replace_and_dict_round_trip():
    m = rockfrag.Material(2700.0, 50e9, 0.2, 0.5, 0.4, stiffness_scale=0.1)
    assert m.as_dict() == {"density": 2700.0, "young_modulus": 50e9, "poisson_ratio": 0.2,
                           "friction": 0.5, "restitution": 0.4, "stiffness_scale": 0.1,
                           "breakage": False}
    soft = rockfrag.Material.ore().replace(stiffness_scale=0.01)
    assert soft.stiffness_scale == 0.01 and soft.has_breakage
    assert soft != rockfrag.Material.ore()
    assert rockfrag.material.material_from_dict(soft.as_dict()) == soft
    assert rockfrag.material.material_from_dict(m.as_dict()) == m


@pytest.mark.parametrize("field, value", [("density", -1.0), ("young_modulus", 0.0),
                                          ("poisson_ratio", 0.5), ("friction", -0.1),
                                          ("restitution", 1.2), ("stiffness_scale", 2.0)])
def test_a_bad_value_names_the_field(field, value):
    args = dict(density=2930.0, young_modulus=52e9, poisson_ratio=0.25, friction=0.59,
                restitution=0.38, stiffness_scale=1.0)
    args[field] = value
    with pytest.raises(ValueError, match=field):
        rockfrag.Material(**args)
    with pytest.raises(ValueError, match=field):
        rockfrag.Material.ore().replace(**{field: value})
