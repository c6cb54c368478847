# Skills of the chapter-8 virtual workbench: two robots that move, grab, store, paint and
# join balls and cubes to the workpiece. A joined piece gets the KB's grid fields
# (kb/study/concepts.yaml): location and attached_to = the workpiece, grid_x/grid_y = the cell
# the dialogue resolved by the snake rule, joined_by; the workpiece records last_added.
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
      colour: {type: choice, values: [red, green, blue, yellow, white, black, grey]}
    outcomes: [success, error]
    effects:
      success:
        - {instance: object, set: colour, value: colour}
  glue:
    inputs:
      part: {type: instance}
      target: {type: instance}
      grid_x: {type: number, required: false}
      grid_y: {type: number, required: false}
    outcomes: [success, error]
    effects:
      success:
        - {instance: part, set: location, value: target}
        - {instance: part, set: attached_to, value: target}
        - {instance: part, set: grid_x, value: grid_x}
        - {instance: part, set: grid_y, value: grid_y}
        - {instance: part, set: joined_by, value: "'glue'"}
        - {instance: target, set: last_added, value: part}
  screw:
    inputs:
      part: {type: instance}
      target: {type: instance}
      grid_x: {type: number, required: false}
      grid_y: {type: number, required: false}
    outcomes: [success, error]
    effects:
      success:
        - {instance: part, set: location, value: target}
        - {instance: part, set: attached_to, value: target}
        - {instance: part, set: grid_x, value: grid_x}
        - {instance: part, set: grid_y, value: grid_y}
        - {instance: part, set: joined_by, value: "'screw'"}
        - {instance: target, set: last_added, value: part}
