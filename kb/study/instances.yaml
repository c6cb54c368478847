# Places of the virtual hall (Fig. 91), metres.
warehouse:
  concepts: [Location]
  labels: {en: [warehouse, storage, stock, shelf], de: [Lager, Warenlager, Regal]}
  properties: {x: 0.0, y: 0.0}
paint_station:
  concepts: [Location]
  labels: {en: [paint station, painting station, paint shop], de: [Lackierstation, Farbstation]}
  properties: {x: 5.0, y: 0.0}
workbench:
  concepts: [Location]
  labels: {en: [workbench, my workbench, my place, here], de: [Werkbank, Arbeitsplatz, hier]}
  properties: {x: 5.0, y: 4.0}
shipping:
  concepts: [Location]
  labels: {en: [shipping, post, customer, shipping station], de: [Versand, Post, Kunde]}
  properties: {x: 0.0, y: 4.0}

# Colours the robots can paint (and the two that exist already).
black:  {concepts: [Colour], labels: {en: [black], de: [schwarz]}, properties: {rgb: "#000000"}}
grey:   {concepts: [Colour], labels: {en: [grey, gray], de: [grau]}, properties: {rgb: "#808080"}}
white:  {concepts: [Colour], labels: {en: [white], de: [weiß, weiss]}, properties: {rgb: "#ffffff"}}
red:    {concepts: [Colour], labels: {en: [red], de: [rot]}, properties: {rgb: "#e53935"}}
green:  {concepts: [Colour], labels: {en: [green], de: [grün, gruen]}, properties: {rgb: "#43a047"}}
blue:   {concepts: [Colour], labels: {en: [blue], de: [blau]}, properties: {rgb: "#1e88e5"}}
yellow: {concepts: [Colour], labels: {en: [yellow], de: [gelb]}, properties: {rgb: "#fdd835"}}

# Directions relative to the piece added last (Appendix A.1).
left:   {concepts: [Direction], labels: {en: [left, to the left], de: [links, nach links]}, properties: {dx: -1, dy: 0}}
right:  {concepts: [Direction], labels: {en: [right, to the right], de: [rechts, nach rechts]}, properties: {dx: 1, dy: 0}}
top:    {concepts: [Direction], labels: {en: [top, above, up], de: [oben, nach oben]}, properties: {dx: 0, dy: 1}}
bottom: {concepts: [Direction], labels: {en: [bottom, below, down, underneath, beneath], de: [unten, nach unten, darunter]}, properties: {dx: 0, dy: -1}}

# The workpiece with its grey start piece in the middle.
workpiece_1:
  concepts: [Workpiece]
  labels: {en: [workpiece, my workpiece], de: [Werkstück, mein Werkstück]}
  properties: {location: workbench, last_added: start_piece}
start_piece:
  concepts: [StartPiece]
  labels: {en: [start piece, grey start piece], de: [Anfangsstück, graues Anfangsstück]}
  properties: {location: workpiece_1, attached_to: workpiece_1, grid_x: 0, grid_y: 0}

# Only black balls and cubes in the warehouse.
ball_1: {concepts: [Ball], labels: {en: [ball 1], de: [Kugel 1]}, properties: {location: warehouse}}
ball_2: {concepts: [Ball], labels: {en: [ball 2], de: [Kugel 2]}, properties: {location: warehouse}}
ball_3: {concepts: [Ball], labels: {en: [ball 3], de: [Kugel 3]}, properties: {location: warehouse}}
ball_4: {concepts: [Ball], labels: {en: [ball 4], de: [Kugel 4]}, properties: {location: warehouse}}
ball_5: {concepts: [Ball], labels: {en: [ball 5], de: [Kugel 5]}, properties: {location: warehouse}}
ball_6: {concepts: [Ball], labels: {en: [ball 6], de: [Kugel 6]}, properties: {location: warehouse}}
cube_1: {concepts: [Cube], labels: {en: [cube 1], de: [Würfel 1]}, properties: {location: warehouse}}
cube_2: {concepts: [Cube], labels: {en: [cube 2], de: [Würfel 2]}, properties: {location: warehouse}}
cube_3: {concepts: [Cube], labels: {en: [cube 3], de: [Würfel 3]}, properties: {location: warehouse}}
cube_4: {concepts: [Cube], labels: {en: [cube 4], de: [Würfel 4]}, properties: {location: warehouse}}
cube_5: {concepts: [Cube], labels: {en: [cube 5], de: [Würfel 5]}, properties: {location: warehouse}}
cube_6: {concepts: [Cube], labels: {en: [cube 6], de: [Würfel 6]}, properties: {location: warehouse}}

# The two robots the participant commands.
transporter_1:
  concepts: [Transporter]
  labels: {en: [transporter, transport robot], de: [Transporter]}
  properties:
    location: warehouse
    in_service: true
    skill_durations_s: {grab: 5, store: 3}
assembler_1:
  concepts: [PaintAssemblyRobot]
  labels: {en: [assembly robot, painting robot], de: [Montageroboter, Lackierroboter]}
  properties:
    location: workbench
    in_service: true
    skill_durations_s: {paint: 15, glue: 10, screw: 12, grab: 5}
