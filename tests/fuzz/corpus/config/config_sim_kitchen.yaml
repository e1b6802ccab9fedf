# Kitchens: 32 seeded room instances. Room i is generated from (family, i)
# alone, so every run, machine and split sees the same rooms.
family: kitchen
instances: 32
splits: {train: [0, 24], val: [24, 28], test: [28, 32]}   # instance index ranges [from, to)
size: {length: [4.0, 10.5], width: [4.0, 8.5], height: [2.5, 3.2]}   # floor sizes stratified over these ranges
materials:   # acoustic surfaces (Resonance Audio names) and the floor's own impact modes
  floor: [PolishedConcreteOrTile, LinoleumOnConcrete, ParquetOnConcrete]
  walls: [PlasterSmooth, PlasterRough, ConcreteBlockPainted]
  ceiling: [AcousticCeilingTiles]
furniture:   # solid boxes: [length, depth, height] ranges; against_wall snaps to a wall
  - {type: counter,   count: [2, 4], size: [[1.2, 2.4], [0.6, 0.65], [0.88, 0.92]], against_wall: true}
  - {type: fridge,    count: [1, 1], size: [[0.6, 0.8], [0.65, 0.75], [1.7, 1.9]], against_wall: true}
  - {type: table,     count: [1, 1], size: [[0.9, 1.6], [0.8, 1.0], [0.72, 0.78]], against_wall: false}
  - {type: chair,     count: [2, 4], size: [[0.42, 0.5], [0.42, 0.5], [0.85, 0.95]], against_wall: false}
  - {type: shelf,     count: [0, 2], size: [[0.8, 1.2], [0.3, 0.4], [1.6, 2.0]], against_wall: true}
