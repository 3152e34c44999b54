# Repeated impacts, full size: 400 particles of 37.5 mm limestone_1 (shape #1) hit a steel plate 20 times
# at 10.5 J/kg (damage constant gamma 2.5). After the first contact of each drop has ended, the
# broken particles leave the run and the survivors are put back just above the plate at the
# impact velocity, no spin, a new random orientation. Cumulative fraction broken after each drop
# against the exact Tavares result (breakage/Population.hpp repeated_impact_broken).
#     oredem run cases/verification/repeated_impacts_limestone_gamma2.5.yaml
# The other size is repeated_impacts_limestone_gamma2.5_ci.yaml (100 particles).
materials_file: ../materials.yaml
verification:
  type: repeated_impacts
  material: limestone_1
  size: 37.5 mm
  shape: { preset: 1, seed: 7 }
  energy: 10.5 J/kg
  drops: 20
  particles_per_energy: 400
  seed: 21
  min_size: 5.0 mm
  gamma: 2.5
  plate_material: steel
  gap: 0.05
