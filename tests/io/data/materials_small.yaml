# Fixture for tests/io/test_materials_file.cpp: the optional forms of the materials format.
materials:
  ore:
    density: 2.93 g/cm3
    young_modulus: 0.5 GPa
    breakage:
      model: tavares
      e_inf: 213.5 J/kg
      d0: 8.073 mm
      phi: 1.219
      sigma: 0.799
      e_max: 2 kJ/kg
      gamma: 5
      A: 67.7                 # bare: percent
      b_prime: 0.029
      tn: { t1.2: [0.51, 11.95], t1.5: [1.07, 13.87], t2: [1.01, 8.09], t4: [1.08, 3.03],
            t25: [1.01, 0.53], t50: [1.03, 0.36], t75: [1.03, 0.30] }
  jk_ore:
    density: 2700 kg/m3
    young_modulus: 5e8 Pa
    breakage:
      model: ab_t10
      M: 55 %
      S: 0.0123 kg/J
      d_ref: 10 mm
      e_min_ref: 0.5 J/kg
      tn: { t1.2: [0.51, 11.95], t1.5: [1.07, 13.87], t2: [1.01, 8.09], t4: [1.08, 3.03],
            t25: [1.01, 0.53], t50: [1.03, 0.36], t75: [1.03, 0.30] }
      min_specific_energy: 0.2 J/kg
      min_breakage_ratio: 4 %
  ball:
    density: 7800 kg/m3
    young_modulus: 5e9 Pa
    breakage: { model: unbreakable }
pairs:
  - materials: [ore, ball]
    static_friction: 0.5
    dynamic_friction: 0.4
    restitution: 0.3
  - { materials: [ball, ball], static_friction: 0.3, dynamic_friction: 0.3, tangential_stiffness_ratio: 0.8, restitution: 0.6 }
