# Repeated impacts of the Ab-t10 model, CI size (tests/verification): 100 particles of 10 mm ab_t10_ore
# (shape #1, cases/materials_ab_t10.yaml; E_min = 50 J/kg at this size) hit a steel plate 10 times at
# 150 J/kg. After the first contact of each drop has ended, the broken particles leave the run and the
# survivors are put back just above the plate at the impact velocity, no spin, a new random
# orientation. Cumulative fraction broken after each drop against (3.39) at E_cum = n (E - E_min)
# (breakage/Population.hpp repeated_impact_broken) and, the reference it is held to, against the same
# with each drop at the share of E a rigid body stores in a random orientation (varying_impacts_broken).
#     oredem run cases/verification/repeated_impacts_ab_t10_ci.yaml
# The other size is repeated_impacts_ab_t10.yaml (400 particles).
materials_file: ../materials_ab_t10.yaml
verification:
  type: repeated_impacts
  material: ab_t10_ore
  size: 10 mm
  shape: { preset: 1, seed: 7 }
  energy: 150 J/kg
  drops: 10
  particles_per_energy: 100
  seed: 21
  min_size: 1.0 mm
  plate_material: steel
  gap: 0.05
