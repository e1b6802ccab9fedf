# The 30 categories of the Find Fallen Objects benchmark, in its index order
# (Gan et al., "Finding Fallen Objects Via Asynchronous Audio-Visual Integration", CVPR 2022).
#   shape:     the builder of the category's procedural shape
#              (sim_bridge/src/object_shape.cpp): parts, proportions and the
#              resting pose are drawn per instance
#   size:      range of the largest dimension, metres
#   materials: the audio materials it can be made of (mode tables)
# mass = density(material) * volume of the shape's mesh (hollow things are
# hollow: walls a few millimetres thick). Sizes are our estimates of everyday
# objects.
categories:
  - {name: bookend, shape: bookend, size: [0.12, 0.20], materials: [metal, wood_hard, stone]}
  - {name: bottle, shape: bottle, size: [0.20, 0.32], materials: [glass, plastic_hard]}
  - {name: bottle cork, shape: bottle_cork, size: [0.03, 0.05], materials: [wood_soft]}
  - {name: bowl, shape: bowl, size: [0.12, 0.25], materials: [ceramic, glass, wood_medium]}
  - {name: box, shape: box, size: [0.10, 0.30], materials: [cardboard, wood_medium]}
  - {name: calculator, shape: calculator, size: [0.12, 0.18], materials: [plastic_hard]}
  - {name: candle, shape: candle, size: [0.08, 0.20], materials: [plastic_hard]}
  - {name: clothesbrush, shape: clothesbrush, size: [0.15, 0.25], materials: [wood_medium, plastic_hard]}
  - {name: coaster, shape: coaster, size: [0.09, 0.11], materials: [wood_soft, wood_hard, stone]}
  - {name: cup, shape: cup, size: [0.08, 0.12], materials: [ceramic, glass, plastic_hard]}
  - {name: flashlight battery, shape: flashlight_battery, size: [0.04, 0.06], materials: [metal]}
  - {name: fork, shape: fork, size: [0.17, 0.21], materials: [metal]}
  - {name: golf ball, shape: golf_ball, size: [0.042, 0.044], materials: [plastic_hard]}
  - {name: headphone, shape: headphone, size: [0.15, 0.22], materials: [plastic_hard]}
  - {name: ipod, shape: ipod, size: [0.09, 0.11], materials: [metal, plastic_hard]}
  - {name: jug, shape: jug, size: [0.18, 0.30], materials: [ceramic, glass, plastic_hard]}
  - {name: key, shape: key, size: [0.05, 0.07], materials: [metal]}
  - {name: kitchen utensil, shape: kitchen_utensil, size: [0.20, 0.32], materials: [metal, wood_hard, plastic_hard]}
  - {name: knife, shape: knife, size: [0.18, 0.30], materials: [metal]}
  - {name: pen, shape: pen, size: [0.13, 0.15], materials: [plastic_hard, metal]}
  - {name: pepper mill, shape: pepper_mill, size: [0.15, 0.25], materials: [wood_hard, metal]}
  - {name: shirt button, shape: shirt_button, size: [0.01, 0.02], materials: [plastic_hard]}
  - {name: soda can, shape: soda_can, size: [0.115, 0.125], materials: [metal]}
  - {name: spoon, shape: spoon, size: [0.14, 0.20], materials: [metal]}
  - {name: toaster, shape: toaster, size: [0.25, 0.32], materials: [metal]}
  - {name: toothbrush, shape: toothbrush, size: [0.17, 0.19], materials: [plastic_hard]}
  - {name: toy, shape: toy, size: [0.08, 0.25], materials: [plastic_hard, plastic_soft_foam, wood_medium]}
  - {name: vase, shape: vase, size: [0.15, 0.35], materials: [ceramic, glass]}
  - {name: watch, shape: watch, size: [0.04, 0.05], materials: [metal]}
  - {name: wineglass, shape: wineglass, size: [0.15, 0.22], materials: [glass]}

# Audio materials: those of the benchmark's target models (Gan et al. 2022),
# with the density table of ThreeDWorld's PyImpact (threedworld-mit/tdw).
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
