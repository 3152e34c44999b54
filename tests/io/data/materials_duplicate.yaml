# Fixture: the material 'ore' is defined twice (lines 3 and 7).
materials:
  ore:
    density: 2930 kg/m3
    young_modulus: 5e8 Pa
    breakage: unbreakable
  ore:
    density: 2790 kg/m3
    young_modulus: 5e8 Pa
    breakage: unbreakable
