# The 30 Find Fallen Objects categories (REFERENCE section 1, in index order).
#   size:      range of the largest dimension, metres
#   shape:     box | cylinder | sphere, the primitive that fills the bounding
#              box (a cylinder's axis along the first dimension)
#   dims:      bounding box relative to the largest dimension
#   fill:      solid fraction of the shape's volume (hollow things are low);
#              mass = density(material) * shape volume * fill
#   materials: the audio materials it can be made of (mode tables)
# Sizes, aspect ratios and fills are our estimates of everyday objects.
categories:
  - {name: bookend, shape: box,            size: [0.12, 0.20], dims: [1, 0.6, 0.15], fill: 0.5,  materials: [metal, wood_hard, stone]}
  - {name: bottle, shape: cylinder,             size: [0.20, 0.32], dims: [1, 0.3, 0.3],  fill: 0.15, materials: [glass, plastic_hard]}
  - {name: bottle cork, shape: cylinder,        size: [0.03, 0.05], dims: [1, 0.6, 0.6],  fill: 0.99, materials: [wood_soft]}
  - {name: bowl, shape: cylinder,               size: [0.12, 0.25], dims: [1, 1, 0.4],    fill: 0.19, materials: [ceramic, glass, wood_medium]}
  - {name: box, shape: box,                size: [0.10, 0.30], dims: [1, 0.7, 0.5],  fill: 0.05, materials: [cardboard, wood_medium]}
  - {name: calculator, shape: box,         size: [0.12, 0.18], dims: [1, 0.55, 0.1], fill: 0.6,  materials: [plastic_hard]}
  - {name: candle, shape: cylinder,             size: [0.08, 0.20], dims: [1, 0.35, 0.35], fill: 1.0,  materials: [plastic_hard]}
  - {name: clothesbrush, shape: box,       size: [0.15, 0.25], dims: [1, 0.3, 0.2],  fill: 0.5,  materials: [wood_medium, plastic_hard]}
  - {name: coaster, shape: cylinder,            size: [0.09, 0.11], dims: [1, 1, 0.06],   fill: 0.99, materials: [wood_soft, wood_hard, stone]}
  - {name: cup, shape: cylinder,                size: [0.08, 0.12], dims: [1, 0.9, 0.9],  fill: 0.19, materials: [ceramic, glass, plastic_hard]}
  - {name: flashlight battery, shape: cylinder, size: [0.04, 0.06], dims: [1, 0.3, 0.3],  fill: 0.99, materials: [metal]}
  - {name: fork, shape: box,               size: [0.17, 0.21], dims: [1, 0.14, 0.02], fill: 0.3, materials: [metal]}
  - {name: golf ball, shape: sphere,          size: [0.042, 0.044], dims: [1, 1, 1],    fill: 1.0,  materials: [plastic_hard]}
  - {name: headphone, shape: box,          size: [0.15, 0.22], dims: [1, 0.8, 0.4],  fill: 0.1,  materials: [plastic_hard]}
  - {name: ipod, shape: box,               size: [0.09, 0.11], dims: [1, 0.55, 0.08], fill: 0.8, materials: [metal, plastic_hard]}
  - {name: jug, shape: cylinder,                size: [0.18, 0.30], dims: [1, 0.6, 0.6],  fill: 0.15, materials: [ceramic, glass, plastic_hard]}
  - {name: key, shape: box,                size: [0.05, 0.07], dims: [1, 0.4, 0.05], fill: 0.5,  materials: [metal]}
  - {name: kitchen utensil, shape: box,    size: [0.20, 0.32], dims: [1, 0.2, 0.05], fill: 0.3,  materials: [metal, wood_hard, plastic_hard]}
  - {name: knife, shape: box,              size: [0.18, 0.30], dims: [1, 0.12, 0.02], fill: 0.5, materials: [metal]}
  - {name: pen, shape: cylinder,                size: [0.13, 0.15], dims: [1, 0.07, 0.07], fill: 0.64, materials: [plastic_hard, metal]}
  - {name: pepper mill, shape: cylinder,        size: [0.15, 0.25], dims: [1, 0.3, 0.3],  fill: 0.64,  materials: [wood_hard, metal]}
  - {name: shirt button, shape: cylinder,       size: [0.01, 0.02], dims: [1, 1, 0.2],    fill: 0.89,  materials: [plastic_hard]}
  - {name: soda can, shape: cylinder,           size: [0.115, 0.125], dims: [1, 0.55, 0.55], fill: 0.04, materials: [metal]}
  - {name: spoon, shape: box,              size: [0.14, 0.20], dims: [1, 0.2, 0.03], fill: 0.3,  materials: [metal]}
  - {name: toaster, shape: box,            size: [0.25, 0.32], dims: [1, 0.6, 0.65], fill: 0.08, materials: [metal]}
  - {name: toothbrush, shape: box,         size: [0.17, 0.19], dims: [1, 0.08, 0.1], fill: 0.4,  materials: [plastic_hard]}
  - {name: toy, shape: box,                size: [0.08, 0.25], dims: [1, 0.7, 0.6],  fill: 0.3,  materials: [plastic_hard, plastic_soft_foam, wood_medium]}
  - {name: vase, shape: cylinder,               size: [0.15, 0.35], dims: [1, 0.45, 0.45], fill: 0.15, materials: [ceramic, glass]}
  - {name: watch, shape: box,              size: [0.04, 0.05], dims: [1, 0.8, 0.25], fill: 0.5,  materials: [metal]}
  - {name: wineglass, shape: cylinder,          size: [0.15, 0.22], dims: [1, 0.4, 0.4],  fill: 0.06, materials: [glass]}

# Audio materials (REFERENCE section 1 and 3).
#   density:     kg/m^3 (PyImpact's table)
#   restitution: bounciness; resonance: decay-time scale; amp: peak level of
#                the first impact. Measured: means over ThreeDWorld's
#                objects.csv (cardboard 71 models, ceramic 24, glass 17,
#                metal 59, hardwood 24 -> wood_hard, wood 57 -> wood_medium
#                and wood_soft). Assumed (objects.csv has no such models):
#                stone, plastic_hard, plastic_soft_foam, marked below.
materials:
  metal:             {density: 8450, restitution: 0.45, resonance: 0.64, amp: 0.38}
  plastic_hard:      {density: 1150, restitution: 0.50, resonance: 0.45, amp: 0.25}   # assumed
  ceramic:           {density: 2180, restitution: 0.52, resonance: 0.63, amp: 0.41}
  cardboard:         {density: 698,  restitution: 0.43, resonance: 0.48, amp: 0.11}
  glass:             {density: 2500, restitution: 0.54, resonance: 0.74, amp: 0.38}
  wood_hard:         {density: 1200, restitution: 0.36, resonance: 0.45, amp: 0.29}
  stone:             {density: 2000, restitution: 0.40, resonance: 0.55, amp: 0.40}   # assumed
  plastic_soft_foam: {density: 285,  restitution: 0.20, resonance: 0.20, amp: 0.05}   # assumed
  wood_medium:       {density: 700,  restitution: 0.55, resonance: 0.56, amp: 0.12}
  wood_soft:         {density: 400,  restitution: 0.55, resonance: 0.56, amp: 0.12}

# Floors (acoustic material of the room's floor): whose impact modes the
# struck floor adds (PyImpact tables, largest bucket there is) and how much of
# the object's restitution it keeps (hardness, assumed: hard floors 1.0).
floors:
  PolishedConcreteOrTile: {modes: ceramic_tile, bucket: 3, hardness: 1.0}
  LinoleumOnConcrete:     {modes: vinyl_tile,   bucket: 3, hardness: 0.9}
  ParquetOnConcrete:      {modes: hardwood,     bucket: 3, hardness: 0.9}
  Carpet:                 {modes: fabric,       bucket: 4, hardness: 0.5}
  Marble:                 {modes: stone,        bucket: 3, hardness: 1.0}
