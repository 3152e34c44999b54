# Single impact test, full size: particles of shape #1 of 5.5 mm limestone #1
# (4.75 mm, 6.30 mm) propelled at a steel plate at v = sqrt(2 E), 480 per energy, compared with P0(E) of the
# Tavares model and with P0 at each particle's rigid-body share of E (apps/Verification.hpp;
# shared/spec/MATERIALS_AND_CASES.md, "Verification cases": 5.5 mm particles of all four ores,
# copper ore also at 2.0 and 28.9 mm). The copper 5.5 mm case is single_impact.yaml.
#     oredem run cases/verification/single_impact_limestone_1.yaml    # -> out/single_impact_limestone_1/verification.csv
materials_file: ../materials.yaml
verification:
  type: single_impact
  material: limestone_1
  size_range: [4.75 mm, 6.30 mm]
  shape: { preset: 1, seed: 7 }   # spec shape #1: superquadric 0.8 / 1.0 / 25 corners / degree 3
  energies: [28, 50, 80, 120, 220 J/kg]   # P0 about 0.1 .. 0.9 at the mean size (oredem model)
  particles_per_energy: 480
  seed: 11                        # sizes, orientations, fracture energies
  min_size: 0.55 mm               # x_min = d / 10
  plate_material: steel
  gap: 0.05                       # each particle starts 5% of its size above the plate
