# Study scenario (thesis ch. 8, Appendix A.1): "it" after a delivery, and the snake rule —
# new pieces go next to the piece added last, skipping occupied cells. Cells of jobs still
# running count as occupied; a failed job frees its cell again. glue_object and screw_object
# take the cell as `grid_x`/`grid_y`; their skills' effects record it (simulated by kb_set).
world: study
lang: en
steps:
  - user: "Bring me a ball"
    parse: {intent: bring_object, confidence: 0.95, entities: [{slot: object, value: ball, text: ball}]}
    expect: [{plan: "bring_object(object=ball_1)"}]
  - planned:
      - {robot: transporter_1, skill: grab, location: warehouse, inputs: {object: ball_1}}
      - {robot: transporter_1, skill: move, location: workbench, inputs: {object: ball_1}}
    expect: [{say: announce, contains: ["Transporter brings the ball 1 to the workbench"]}, {submit: true}]
  - submitted: b1
  - job: {id: b1, state: succeeded}
    expect: [{say: done}]

  # "Paint it red" right after the delivery: "it" is the ball just brought.
  - user: "Paint it red"
    parse: {intent: paint_object, confidence: 0.93, entities: [{slot: object, value: "@it", text: it}, {slot: colour, value: red, text: red}]}
    expect: [{plan: "paint_object(object=ball_1, colour=red)"}]
  - planned:
      - {robot: transporter_1, skill: grab, location: workbench, inputs: {object: ball_1}}
      - {robot: transporter_1, skill: move, location: paint_station, inputs: {object: ball_1}}
      - {robot: assembler_1, skill: paint, location: paint_station, inputs: {object: ball_1, colour: red}}
    expect: [{say: announce, contains: ["assembly robot paints the ball 1 at the paint station"]}, {submit: true}]
  - submitted: p1
  - job: {id: p1, state: succeeded}
    expect: [{say: done, contains: ["paint the ball 1 red"]}]

  # Left of the start piece (0,0).
  - user: "Glue it on the left"
    parse: {intent: glue_object, confidence: 0.9, entities: [{slot: object, value: "@it", text: it}, {slot: direction, value: left, text: left}]}
    expect: [{plan: "glue_object(object=ball_1, direction=left, grid_x=-1, grid_y=0)"}]
  - planned:
      - {robot: assembler_1, skill: glue, location: workbench, inputs: {part: ball_1, target: workpiece_1}}
    expect: [{say: announce, contains: ["Assembly robot glues the ball 1 at the workbench"]}, {submit: true}]
  - submitted: g1
  - kb_set: [[ball_1, location, workpiece_1], [ball_1, attached_to, workpiece_1], [ball_1, grid_x, -1], [ball_1, grid_y, 0], [workpiece_1, last_added, ball_1]]
    job: {id: g1, state: succeeded}
    expect: [{say: done}]

  - user: "Bring me a cube"
    parse: {intent: bring_object, confidence: 0.95, entities: [{slot: object, value: cube, text: cube}]}
    expect: [{plan: "bring_object(object=cube_1)"}]
  - planned: [{robot: transporter_1, skill: grab, location: warehouse, inputs: {object: cube_1}}, {robot: transporter_1, skill: move, location: workbench, inputs: {object: cube_1}}]
    expect: [{say: announce}, {submit: true}]
  - submitted: b2
  - job: {id: b2, state: succeeded}
    expect: [{say: done}]

  # On top of the piece added last (the ball at -1,0): -1,1. Screwing takes grid_x/grid_y.
  - user: "Screw it on the top"
    parse: {intent: screw_object, confidence: 0.9, entities: [{slot: object, value: "@it", text: it}, {slot: direction, value: top, text: top}]}
    expect: [{plan: "screw_object(object=cube_1, direction=top, grid_x=-1, grid_y=1)"}]
  - planned: [{robot: assembler_1, skill: screw, location: workbench, inputs: {part: cube_1, target: workpiece_1}}]
    expect: [{say: announce, contains: ["screws the cube 1"]}, {submit: true}]
  - submitted: s1

  # While the screwing still runs: right of -1,1 is 0,1. "a ball" is a free ball, not the
  # one already glued on.
  - user: "Glue a ball on the right"
    parse: {intent: glue_object, confidence: 0.9, entities: [{slot: object, value: ball, text: ball}, {slot: direction, value: right, text: right}]}
    expect: [{plan: 'glue_object(object=ball_2, direction=right, grid_x=0, grid_y=1)'}]
  - planned: [{robot: assembler_1, skill: glue, location: workbench, inputs: {part: ball_2, target: workpiece_1}}]
    expect: [{say: announce}, {submit: true}]
  - submitted: g2
  # The screwing ends; the KB now says the cube (not the ball still being glued) came last,
  # but the ball's cell stays taken and the ball stays the newest piece for this session.
  - kb_set: [[cube_1, location, workpiece_1], [cube_1, attached_to, workpiece_1], [cube_1, grid_x, -1], [cube_1, grid_y, 1], [workpiece_1, last_added, cube_1]]
    job: {id: s1, state: succeeded}
    expect: [{say: done}]

  # Down from 0,1: 0,0 is the start piece, skipped: 0,-1.
  - user: "Glue a cube at the bottom"
    parse: {intent: glue_object, confidence: 0.9, entities: [{slot: object, value: cube, text: cube}, {slot: direction, value: bottom, text: bottom}]}
    expect: [{plan: 'glue_object(object=cube_2, direction=bottom, grid_x=0, grid_y=-1)'}]
  - planned: [{robot: assembler_1, skill: glue, location: workbench, inputs: {part: cube_2, target: workpiece_1}}]
    expect: [{say: announce}, {submit: true}]
  - submitted: g3
  # The ball's gluing fails: its cell 0,1 is free again.
  - job: {id: g2, state: failed, reason: "The glue ran out."}
    expect: [{say: failure, contains: ["glue the ball 2 on the right", "The glue ran out."]}]
  - kb_set: [[cube_2, location, workpiece_1], [cube_2, attached_to, workpiece_1], [cube_2, grid_x, 0], [cube_2, grid_y, -1], [workpiece_1, last_added, cube_2]]
    job: {id: g3, state: succeeded}
    expect: [{say: done}]
  # Up from 0,-1: 0,0 occupied, 0,1 free again. The ball that failed is free and remembered.
  - user: "Glue a ball on top"
    parse: {intent: glue_object, confidence: 0.9, entities: [{slot: object, value: ball, text: ball}, {slot: direction, value: top, text: top}]}
    expect: [{plan: 'glue_object(object=ball_2, direction=top, grid_x=0, grid_y=1)'}]
  - planned: [{robot: assembler_1, skill: glue, location: workbench, inputs: {part: ball_2, target: workpiece_1}}]
    expect: [{say: announce}, {submit: true}]
  - submitted: g4
  # Left of 0,1 is -1,1 (the cube), then -2,1.
  - user: "Glue a cube to the left"
    parse: {intent: glue_object, confidence: 0.9, entities: [{slot: object, value: cube, text: cube}, {slot: direction, value: left, text: left}]}
    expect: [{plan: 'glue_object(object=cube_3, direction=left, grid_x=-2, grid_y=1)'}]
  - planned: [{robot: assembler_1, skill: glue, location: workbench, inputs: {part: cube_3, target: workpiece_1}}]
    expect: [{say: announce}, {submit: true}]
  - submitted: g5
  - user: "What are you doing?"
    parse: {intent: none, confidence: 0.9}
    expect: [{say: info, contains: ["glue the ball 2 on the top", "glue the cube 3 on the left", "waiting in the queue"]}]
  - user: "Ship the workpiece"
    parse: {intent: ship_workpiece, confidence: 0.95}
    expect: [{plan: "ship_workpiece()"}]
