# Feed and discharge: two ores fed at 5 t/h (60 % ore_a, 40 % ore_b by mass) from a belt-like
# inlet into a bin whose floor has a slot; what falls through the slot leaves through an outlet.
#
#     oredem run cases/examples/blend_feed.yaml      # results in out/blend_feed/
#
# In ParaView: particles.xmf coloured by particle_material (feed, holdup and discharge), walls.xmf.
# series.csv: inlet_belt_fed_kg (the feed), mass_in_dem_kg (the holdup), outlet_slot_rate_t_per_h
# and outlet_slot_<ore>_rate_t_per_h (the discharge rate per output interval, per ore),
# mass_balance_residual (initial + fed - in the DEM - fines - discharged - lost, over initial +
# fed: 0 to round-off). discharge.csv lists every particle that left (time, ore, mass, size, id);
# product_size_distribution.csv/.png is the size distribution of what left, per ore.
# The schema of inlets, outlets and sensors is at the top of io/CaseFile.hpp.
materials:
  ore_a:
    density: 2700 kg/m3
    young_modulus: 2e7 Pa         # softened for speed, as in settling_bed.yaml
    breakage: unbreakable
  ore_b:
    density: 4200 kg/m3           # a denser ore: fewer of its particles carry its 40 %
    young_modulus: 2e7 Pa
    breakage: unbreakable
  steel:
    density: 7800 kg/m3
    young_modulus: 5e9 Pa
    breakage: unbreakable
pairs:
  - { materials: [ore_a, ore_a], static_friction: 0.6, dynamic_friction: 0.6, restitution: 0.3 }
  - { materials: [ore_a, ore_b], static_friction: 0.6, dynamic_friction: 0.6, restitution: 0.3 }
  - { materials: [ore_b, ore_b], static_friction: 0.6, dynamic_friction: 0.6, restitution: 0.3 }
  - { materials: [ore_a, steel], static_friction: 0.4, dynamic_friction: 0.4, restitution: 0.3 }
  - { materials: [ore_b, steel], static_friction: 0.4, dynamic_friction: 0.4, restitution: 0.3 }
  - { materials: [steel, steel], static_friction: 0.3, dynamic_friction: 0.3, restitution: 0.3 }

settings:
  duration: 1.5 s
  output_interval: 0.02 s
  seed: 5

shapes:
  ore: { type: generated, preset: 1, seed: 7 }   # spec shape #1
  cube: { type: regular, kind: cube }

walls:                            # a 400 x 300 mm bin, 400 mm high, floor with a 100 mm slot
  floor_left:
    material: steel
    mesh: { type: plane, centre: [-125 mm, 0, 0], normal: [0, 0, 1], u_direction: [1, 0, 0], size: [150 mm, 300 mm] }
  floor_right:
    material: steel
    mesh: { type: plane, centre: [125 mm, 0, 0], normal: [0, 0, 1], u_direction: [1, 0, 0], size: [150 mm, 300 mm] }
  side_x0:
    material: steel
    mesh: { type: plane, centre: [-200 mm, 0, 200 mm], normal: [1, 0, 0], u_direction: [0, 1, 0], size: [300 mm, 400 mm] }
  side_x1:
    material: steel
    mesh: { type: plane, centre: [200 mm, 0, 200 mm], normal: [-1, 0, 0], u_direction: [0, 1, 0], size: [300 mm, 400 mm] }
  side_y0:
    material: steel
    mesh: { type: plane, centre: [0, -150 mm, 200 mm], normal: [0, 1, 0], u_direction: [1, 0, 0], size: [400 mm, 400 mm] }
  side_y1:
    material: steel
    mesh: { type: plane, centre: [0, 150 mm, 200 mm], normal: [0, -1, 0], u_direction: [1, 0, 0], size: [400 mm, 400 mm] }

inlets:
  belt:                           # the end of a belt: particles leave it at 0.4 m/s along x
    area: { rectangle: { centre: [-130 mm, 0, 350 mm], normal: [0, 0, -1], u_direction: [1, 0, 0], size: [120 mm, 260 mm] } }
    mass_rate: 5 t/h
    start_time: 0 s
    stop_time: 1.2 s
    sizes:                        # sieve analysis of the feed, cumulative mass % passing
      passing: [[10 mm, 0 %], [12.5 mm, 30 %], [16 mm, 75 %], [20 mm, 100 %]]
    shape: [{ name: ore, fraction: 0.8 }, { name: cube, fraction: 0.2 }]   # number fractions
    blend: [{ material: ore_a, fraction: 0.6 }, { material: ore_b, fraction: 0.4 }]   # mass fractions
    velocity: [0.4, 0, -0.3 m/s]
    velocity_spread: 0.05 m/s

outlets:
  slot:                           # everything that falls 30 mm below the floor
    half_space: { point: [0, 0, -30 mm], normal: [0, 0, -1] }

sensors:
  bin_top:                        # the feed's stream through the bin's top plane (downward is +)
    point: [0, 0, 300 mm]
    normal: [0, 0, -1]
