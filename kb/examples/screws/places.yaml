# Not in the figures: the two places the instances refer to, and a concept
# with two parents that both declare `dimension`, to show that same-named
# inherited properties are kept apart (Screw.dimension vs Cube.dimension).
concepts:
  Threaded_cube:
    parents: [Screw, Cube]
    doc: A cube with a threaded pin; its screw dimension and cube dimension differ.
    override:
      Screw.type: machine

instances:
  bench:
    concepts: [Location]
    labels: {en: [bench], de: [Werkbank]}
    properties: {x: 0.0, y: 0.0}
  box4:
    concepts: [Location]
    labels: {en: [box 4], de: [Kiste 4]}
    properties: {x: 3.0, y: 4.0}
  TCube_10:
    concepts: [Threaded_cube]
    labels: {en: [threaded cube], de: [Gewindewürfel]}
    properties:
      location: bench
      Screw.dimension: M4
      Cube.dimension: 10mm
      head: hex
