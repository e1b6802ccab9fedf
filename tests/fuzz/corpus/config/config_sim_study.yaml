# Study rooms: 32 seeded room instances (see kitchen.yaml for the format).
family: study
instances: 32
splits: {train: [0, 24], val: [24, 28], test: [28, 32]}
size: {length: [4.0, 10.5], width: [4.0, 8.5], height: [2.5, 3.2]}   # floor sizes stratified over these ranges
materials:
  floor: [ParquetOnConcrete, Carpet, LinoleumOnConcrete]
  walls: [PlasterSmooth, PlasterRough, WoodPanel]
  ceiling: [AcousticCeilingTiles, PlasterSmooth]
furniture:
  - {type: desk,      count: [1, 2], size: [[1.2, 1.8], [0.6, 0.8], [0.72, 0.76]], against_wall: true}
  - {type: shelf,     count: [1, 3], size: [[0.8, 1.6], [0.3, 0.4], [1.8, 2.2]], against_wall: true}
  - {type: sofa,      count: [0, 1], size: [[1.6, 2.2], [0.85, 0.95], [0.8, 0.9]], against_wall: true}
  - {type: table,     count: [0, 1], size: [[0.6, 1.0], [0.5, 0.7], [0.45, 0.5]], against_wall: false}
  - {type: chair,     count: [1, 2], size: [[0.5, 0.6], [0.5, 0.6], [0.9, 1.1]], against_wall: false}
