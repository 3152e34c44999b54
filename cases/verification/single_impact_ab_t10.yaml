# Single impact test of the Ab-t10 model: particles of shape #1 of 5.5 mm
# ab_t10_ore (4.75-6.30 mm, cases/materials_ab_t10.yaml) propelled at a steel plate at v = sqrt(2 E),
# 480 per energy, compared with (3.39) at E_cum = max(0, E - E_min(d)) averaged over the particles and,
# the reference they are held to, with the same at the share of E each stores as a rigid body.
#     oredem run cases/verification/single_impact_ab_t10.yaml
# The other size is single_impact_ab_t10_ci.yaml (96 per energy). Schema: apps/Verification.hpp.
materials_file: ../materials_ab_t10.yaml
verification:
  type: single_impact
  material: ab_t10_ore
  size_range: [4.75 mm, 6.30 mm]
  shape: { preset: 1, seed: 7 }   # spec shape #1
  energies: [200, 350, 550, 850, 1500 J/kg]   # rigid-body P about 0.1 .. 0.9 at 5.5 mm
  particles_per_energy: 480
  seed: 11                        # sizes, orientations and the breakage draws
  min_size: 0.55 mm               # x_min = d / 10
  plate_material: steel
  gap: 0.05
