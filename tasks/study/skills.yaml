# Skills of the chapter-8 virtual workbench: two robots that move, grab, store, paint and
# join balls and cubes to the workpiece. `cell` is the workpiece grid cell ("x,y") the dialogue
# resolved from the direction by the snake rule.
skills:
  move:
    outcomes: [success, navigation_error, error]
    effects:
      success:
        - {instance: robot, set: location, value: location}
  grab:
    inputs:
      object: {type: instance}
      mode: {type: choice, values: [pick, place], default: pick}
    outcomes: [success, error]
    effects:
      success:
        - {when: "mode == 'pick'", instance: object, set: location, value: robot}
        - {when: "mode == 'place'", instance: object, set: location, value: location}
  store:
    inputs:
      object: {type: instance}
    outcomes: [success, error]
    effects:
      success:
        - {instance: object, set: location, value: robot}
  paint:
    inputs:
      object: {type: instance}
      colour: {type: choice, values: [red, green, blue, yellow, white, orange, purple, black]}
    outcomes: [success, error]
    effects:
      success:
        - {instance: object, set: colour, value: colour}
  glue:
    inputs:
      part: {type: instance}
      target: {type: instance}
      cell: {type: text}
    outcomes: [success, error]
    effects:
      success:
        - {instance: part, set: location, value: target}
        - {instance: part, set: cell, value: cell}
        - {instance: part, set: joined_by, value: "'glue'"}
  screw:
    inputs:
      part: {type: instance}
      target: {type: instance}
      cell: {type: text}
    outcomes: [success, error]
    effects:
      success:
        - {instance: part, set: location, value: target}
        - {instance: part, set: cell, value: cell}
        - {instance: part, set: joined_by, value: "'screw'"}
