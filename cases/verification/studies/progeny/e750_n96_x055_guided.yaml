# Study (cases/verification/studies/PROGENY_HIGH_ENERGY.md): drop_weight_fragmentation.yaml
# reduced to one energy, 750 J/kg, 96 originals, x_min 0.55 mm; guided weight (weight: guided; the fragmentation default is free).
materials_file: ../../../materials.yaml
verification:
  type: drop_weight_fragmentation
  material: copper_ore
  size_range: [4.75 mm, 6.30 mm]
  shape: { preset: 1, seed: 7 }
  energies: [750 J/kg]
  particles_per_energy: 96
  seed: 13
  min_size: 0.55 mm
  plate_material: steel
  weight_mass_ratio: 50
  gap: 0.05
  weight: guided
