# Single impact test, full size: particles of shape #1 of 5.5 mm copper ore
# (4.75-6.30 mm) propelled at a steel plate at v = sqrt(2 E), 480 per energy, compared with P0(E)
# of the Tavares model (shared/spec/MATERIALS_AND_CASES.md, "Verification cases").
#     oredem run cases/verification/single_impact.yaml    # -> out/single_impact/verification.csv
# The CI version (96 per energy) is single_impact_ci.yaml. Schema: apps/Verification.hpp.
materials_file: ../materials.yaml
verification:
  type: single_impact
  material: copper_ore            # any of copper_ore, granulite, limestone_1, limestone_2
  size_range: [4.75 mm, 6.30 mm]
  shape: { preset: 1, seed: 7 }   # spec shape #1: superquadric 0.8 / 1.0 / 25 corners / degree 3
  energies: [200, 350, 550, 850, 1500 J/kg]   # P0 about 0.1 .. 0.9 at 5.5 mm
  particles_per_energy: 480
  seed: 11                        # sizes, orientations, fracture energies
  min_size: 0.55 mm               # x_min = d / 10
  plate_material: steel
  gap: 0.05                       # each particle starts 5% of its size above the plate
