# Particles dropped on a turntable: a steel plate spinning at 60 rpm about the vertical axis,
# inside a fixed steel ring. Friction drags the particles along, and series.csv shows the power
# the plate delivers (wall_plate_power_W) and the work it has done (wall_plate_work_J):
#
#     oredem run cases/examples/turntable.yaml --checkpoint-every 0.1s
#
# The plate is a disc (a capped cylinder, 2 mm thick, normals outward so particles rest on its
# top face); it starts turning at 0.05 s, once the particles have landed. Schema: io/CaseFile.hpp.

materials:                  # embedded materials, the format of cases/materials.yaml
  ore:
    density: 2930 kg/m3
    young_modulus: 5e7 Pa     # 10x softer than the spec's ores (5e8 Pa): ~3x fewer steps, a quick example
    breakage: unbreakable   # no breakage in this case
  steel:
    density: 7800 kg/m3
    young_modulus: 5e9 Pa
    breakage: unbreakable
pairs:
  - { materials: [ore, ore], static_friction: 0.8, dynamic_friction: 0.8, restitution: 0.3 }
  - { materials: [ore, steel], static_friction: 0.5, dynamic_friction: 0.5, restitution: 0.3 }
  - { materials: [steel, steel], static_friction: 0.3, dynamic_friction: 0.3, restitution: 0.3 }

settings:
  duration: 0.3 s
  output_interval: 0.01 s
  timestep: auto
  seed: 3

shapes:
  ore1: { type: generated, preset: 1, seed: 1 }
  ore4: { type: generated, preset: 4, seed: 2 }

walls:
  plate:
    material: steel
    mesh: { type: cylinder, radius: 40 mm, height: 2 mm, base: [0, 0, -2 mm], facing: outward, ends: capped, segments: 64 }
    motion:
      type: rotation
      speed: 60 rpm           # about axis (default +z) through point (default the origin)
      start_time: 0.05 s
  ring:                       # keeps the particles on the plate (inward normals)
    material: steel
    mesh: { type: cylinder, radius: 42 mm, height: 30 mm, base: [0, 0, -2 mm], facing: inward, segments: 64 }

particles:
  - type: lattice
    shape:                    # a mix of two shapes by number fraction
      - { name: ore1, fraction: 0.6 }
      - { name: ore4, fraction: 0.4 }
    material: ore
    size_range: [5 mm, 7 mm]  # sieve sizes drawn uniformly (binned into at most 64 classes)
    region: { box: { min: [-25, -25, 2 mm], max: [25, 25, 27 mm] } }
    count: 80
