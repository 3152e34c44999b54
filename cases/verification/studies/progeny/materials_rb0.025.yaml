# Materials of the reference cases, with units (read by io/MaterialsFile.hpp, which documents the format).
# Values: shared/spec/MATERIALS_AND_CASES.md, tables "Breakage parameters of four ores (Tavares
# model)" and "Contact parameters". Emax is not given for these ores: e_max is none (no truncation).
# min_specific_energy and min_breakage_ratio are not in the table (spec BREAKAGE_MODEL.md sections 3
# and 9): the defaults 0.1 J/kg and 1/20 are written out here so that they are visible.
materials:
  copper_ore:  # copper ore
    density: 2930 kg/m3
    young_modulus: 5e8 Pa         # bulk Young's modulus; cases may override it (cone crusher: 1e8)
    breakage:
      model: tavares
      e_inf: 213.5 J/kg
      d0: 8.073 mm
      phi: 1.219
      sigma: 0.799
      e_max: none
      gamma: 5.0
      A: 67.7 %
      b_prime: 0.029
      tn:                         # alpha, beta of the incomplete beta function (3.26)
        t1.2: [0.51, 11.95]
        t1.5: [1.07, 13.87]
        t2: [1.01, 8.09]
        t4: [1.08, 3.03]
        t25: [1.01, 0.53]
        t50: [1.03, 0.36]
        t75: [1.03, 0.30]
      min_specific_energy: 0.1 J/kg
      min_breakage_ratio: 0.025
  granulite:
    density: 2790 kg/m3
    young_modulus: 5e8 Pa         # bulk Young's modulus; cases may override it (cone crusher: 1e8)
    breakage:
      model: tavares
      e_inf: 130.7 J/kg
      d0: 1.10 mm
      phi: 1.990
      sigma: 0.903
      e_max: none
      gamma: 5.4
      A: 47.5 %
      b_prime: 0.027
      tn:                         # alpha, beta of the incomplete beta function (3.26)
        t1.2: [0.43, 10.26]
        t1.5: [0.92, 10.74]
        t2: [1.31, 9.15]
        t4: [1.18, 2.97]
        t25: [0.93, 0.49]
        t50: [0.92, 0.39]
        t75: [0.90, 0.31]
      min_specific_energy: 0.1 J/kg
      min_breakage_ratio: 0.05
  limestone_1:  # limestone #1
    density: 2710 kg/m3
    young_modulus: 5e8 Pa         # bulk Young's modulus; cases may override it (cone crusher: 1e8)
    breakage:
      model: tavares
      e_inf: 7.0 J/kg
      d0: 100 mm
      phi: 0.8
      sigma: 0.801
      e_max: none
      gamma: 5.4
      A: 53.3 %
      b_prime: 0.033
      tn:                         # alpha, beta of the incomplete beta function (3.26)
        t1.2: [0.19, 7.78]
        t1.5: [0.56, 7.51]
        t2: [0.78, 5.55]
        t4: [1.12, 3.01]
        t25: [1.17, 0.54]
        t50: [1.43, 0.40]
        t75: [1.92, 0.42]
      min_specific_energy: 0.1 J/kg
      min_breakage_ratio: 0.05
  limestone_2:  # limestone #2
    density: 2980 kg/m3
    young_modulus: 5e8 Pa         # bulk Young's modulus; cases may override it (cone crusher: 1e8)
    breakage:
      model: tavares
      e_inf: 150 J/kg
      d0: 0.79 mm
      phi: 1.3
      sigma: 0.600
      e_max: none
      gamma: 5.0
      A: 63.4 %
      b_prime: 0.033
      tn:                         # alpha, beta of the incomplete beta function (3.26)
        t1.2: [0.08, 8.76]
        t1.5: [0.56, 7.48]
        t2: [1.31, 7.57]
        t4: [1.21, 3.03]
        t25: [0.98, 0.50]
        t50: [0.98, 0.31]
        t75: [0.95, 0.22]
      min_specific_energy: 0.1 J/kg
      min_breakage_ratio: 0.05
  steel:
    density: 7800 kg/m3
    young_modulus: 1e11 Pa           # the single-particle tests' value; the bed and HSI cases use 5e9 Pa,
                                     # the cone crusher 1e9 Pa: cases override it
    breakage: unbreakable

# Contact parameters of every pair (spec table "Contact parameters").
pairs:
  # ore/ore
  - { materials: [copper_ore, copper_ore], static_friction: 0.8, dynamic_friction: 0.8, tangential_stiffness_ratio: 1, restitution: 0.3 }
  - { materials: [copper_ore, granulite], static_friction: 0.8, dynamic_friction: 0.8, tangential_stiffness_ratio: 1, restitution: 0.3 }
  - { materials: [copper_ore, limestone_1], static_friction: 0.8, dynamic_friction: 0.8, tangential_stiffness_ratio: 1, restitution: 0.3 }
  - { materials: [copper_ore, limestone_2], static_friction: 0.8, dynamic_friction: 0.8, tangential_stiffness_ratio: 1, restitution: 0.3 }
  - { materials: [granulite, granulite], static_friction: 0.8, dynamic_friction: 0.8, tangential_stiffness_ratio: 1, restitution: 0.3 }
  - { materials: [granulite, limestone_1], static_friction: 0.8, dynamic_friction: 0.8, tangential_stiffness_ratio: 1, restitution: 0.3 }
  - { materials: [granulite, limestone_2], static_friction: 0.8, dynamic_friction: 0.8, tangential_stiffness_ratio: 1, restitution: 0.3 }
  - { materials: [limestone_1, limestone_1], static_friction: 0.8, dynamic_friction: 0.8, tangential_stiffness_ratio: 1, restitution: 0.3 }
  - { materials: [limestone_1, limestone_2], static_friction: 0.8, dynamic_friction: 0.8, tangential_stiffness_ratio: 1, restitution: 0.3 }
  - { materials: [limestone_2, limestone_2], static_friction: 0.8, dynamic_friction: 0.8, tangential_stiffness_ratio: 1, restitution: 0.3 }
  # ore/steel
  - { materials: [copper_ore, steel], static_friction: 0.5, dynamic_friction: 0.5, tangential_stiffness_ratio: 1, restitution: 0.3 }
  - { materials: [granulite, steel], static_friction: 0.5, dynamic_friction: 0.5, tangential_stiffness_ratio: 1, restitution: 0.3 }
  - { materials: [limestone_1, steel], static_friction: 0.5, dynamic_friction: 0.5, tangential_stiffness_ratio: 1, restitution: 0.3 }
  - { materials: [limestone_2, steel], static_friction: 0.5, dynamic_friction: 0.5, tangential_stiffness_ratio: 1, restitution: 0.3 }
  # steel/steel
  - { materials: [steel, steel], static_friction: 0.3, dynamic_friction: 0.3, tangential_stiffness_ratio: 1, restitution: 0.3 }
