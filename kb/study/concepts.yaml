# Chapter-8 study (thesis §8.1, Appendix A.1): a virtual workbench where a
# workpiece grows from a grey start piece; balls and cubes exist only in black
# in the warehouse, robots paint them, bring them, and glue or screw them on.
#
# Workpiece grid: every attached piece has `attached_to` (the workpiece),
# `grid_x`/`grid_y` (the start piece is 0/0, x grows to the right, y upwards)
# and `joined_by` (glue | screw); the workpiece records `last_added`. The snake
# rule: the new piece goes next to `last_added` in the asked `Direction`
# (dx/dy), skipping cells already occupied (see skillmesh_ontology::grid).
# An attached piece's `location` is the workpiece, so it travels with it.

Colour:
  properties:
    rgb: {type: string}
  labels: {en: [colour, color], de: [Farbe]}

Direction:
  properties:
    dx: {type: integer}
    dy: {type: integer}
  labels: {en: [direction, side], de: [Richtung, Seite]}

StudyPiece:
  parents: [Object, GraspableEntity, StorableEntity, PaintableEntity, GlueableEntity, ScrewableEntity]
  properties:
    shape: {type: string}
    colour: {type: ref, concept: Colour, default: black}
    attached_to: {type: ref, concept: Workpiece}
    grid_x: {type: integer}
    grid_y: {type: integer}
    joined_by: {type: string}
    weight_g: {type: number, unit: g, default: 50}
  labels: {en: [object, piece, part], de: [Objekt, Teil]}

Ball:
  parents: [StudyPiece]
  override: {shape: ball}
  labels: {en: [ball, sphere], de: [Kugel, Ball]}

Cube:
  parents: [StudyPiece]
  override: {shape: cube}
  labels: {en: [cube, block, rectangle], de: [Würfel, Quader, Rechteck, Klotz, Block]}

StartPiece:
  parents: [StudyPiece]
  override: {shape: cube, colour: grey}
  labels: {en: [start piece, grey piece], de: [Anfangsstück, graues Stück]}

Workpiece:
  parents: [Object, GraspableEntity, StorableEntity]
  properties:
    last_added: {type: ref, concept: StudyPiece}
  labels: {en: [workpiece, my workpiece, work piece], de: [Werkstück]}

StudyRobot:
  parents: [Robot]
  properties:
    speed_mps: {type: number, unit: m/s, default: 0}
    gripper: {type: string, default: metal}
    payload_g: {type: number, unit: g}
    storage_capacity: {type: integer, default: 0}
    carry_limit_g: {type: number, unit: g, default: 0}
    skill_durations_s: {type: object}

Transporter:
  parents: [StudyRobot, MoveSkill, GrabSkill, StoreSkill]
  override: {speed_mps: 1.0, payload_g: 2000, storage_capacity: 4, carry_limit_g: 4000}
  skills: {move: all, grab: all, store: all}
  labels: {en: [transporter, transport robot], de: [Transporter, Transportroboter]}

# A gantry over the paint station and the workbench: paints there, assembles here.
PaintAssemblyRobot:
  parents: [StudyRobot, PaintSkill, GlueSkill, ScrewSkill, GrabSkill]
  override: {payload_g: 1000}
  skills:
    paint: [paint_station]
    glue: [workbench]
    screw: [workbench]
    grab: [paint_station, workbench]
  labels: {en: [assembly robot, painting robot, painter], de: [Montageroboter, Lackierroboter]}
