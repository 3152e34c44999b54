# Fixture: a pair names a material that is not defined (line 12).
materials:
  ore:
    density: 2930 kg/m3
    young_modulus: 5e8 Pa
    breakage: unbreakable
pairs:
  - materials: [ore, ore]
    static_friction: 0.8
    dynamic_friction: 0.8
    restitution: 0.3
  - materials: [ore, steal]
    static_friction: 0.5
    dynamic_friction: 0.5
    restitution: 0.3
