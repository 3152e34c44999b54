# A made-up but plausible Ab-t10 ore for the Ab-t10 verification cases (cases/verification/*_ab_t10*.yaml),
# with the steel of cases/materials.yaml. Read by io/MaterialsFile.hpp, which documents the format.
#
# (3.39)-(3.42) of shared/spec/BREAKAGE_MODEL.md are the Shi & Kojovic (2007) breakage probability
# P = 1 - exp(-f_mat x (E - E_min)) with f_mat = S / d_ref and x E_min = e_min_ref d_ref:
#   S = 0.004 kg/J at d_ref = 10 mm is f_mat = 0.4 kg/(J m) (their ores: about 0.3-2 kg/(J m)),
#   e_min_ref = 50 J/kg at 10 mm is x E_min = 0.5 J m/kg (their ores: about 0.2-1 J m/kg),
# so that 5.5 mm particles hit at 200-1500 J/kg (storing about 0.76 of it, spec section 3) break with
# P about 0.1-0.9. M = 50 % is a typical JK A (maximum t10); the t_n of (3.26) are copper ore's.
materials:
  ab_t10_ore:
    density: 2800 kg/m3
    young_modulus: 5e8 Pa
    breakage:
      model: ab_t10
      M: 50 %
      S: 0.004 kg/J
      d_ref: 10 mm
      e_min_ref: 50 J/kg
      tn:                         # alpha, beta of the incomplete beta function (3.26): copper ore's
        t1.2: [0.51, 11.95]
        t1.5: [1.07, 13.87]
        t2: [1.01, 8.09]
        t4: [1.08, 3.03]
        t25: [1.01, 0.53]
        t50: [1.03, 0.36]
        t75: [1.03, 0.30]
      min_specific_energy: 0.1 J/kg
      min_breakage_ratio: 0.05
  steel:
    density: 7800 kg/m3
    young_modulus: 1e11 Pa
    breakage: unbreakable
pairs:
  - { materials: [ab_t10_ore, ab_t10_ore], static_friction: 0.8, dynamic_friction: 0.8, tangential_stiffness_ratio: 1, restitution: 0.3 }
  - { materials: [ab_t10_ore, steel], static_friction: 0.5, dynamic_friction: 0.5, tangential_stiffness_ratio: 1, restitution: 0.3 }
  - { materials: [steel, steel], static_friction: 0.3, dynamic_friction: 0.3, tangential_stiffness_ratio: 1, restitution: 0.3 }
