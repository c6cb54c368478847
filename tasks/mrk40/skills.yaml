# MRK4.0 skills (thesis Table 4): what each takes, how it can end, and what it does to the
# knowledge base. `robot` is the robot that acted, `location` the robot node's location.
# An object held or stored by a robot has location = the robot; it follows the robot's moves.
skills:
  move:
    description: Drive or fly to the location.
    outcomes: [success, navigation_error, error]
    effects:
      success:
        - {instance: robot, set: location, value: location}
  grab:
    description: Pick the object up at the location, or (mode place) put it down there.
    inputs:
      object: {type: instance}
      mode: {type: choice, values: [pick, place], default: pick}
    outcomes: [success, error]
    effects:
      success:
        - {when: "mode == 'pick'", instance: object, set: location, value: robot}
        - {when: "mode == 'place'", instance: object, set: location, value: location}
  store:
    description: Put the object on the robot's own storage (table, toolbox) at the location.
    inputs:
      object: {type: instance}
    outcomes: [success, error]
    effects:
      success:
        - {instance: object, set: location, value: robot}
  glue:
    description: Glue part to target at the location; part then travels with target.
    inputs:
      part: {type: instance}
      target: {type: instance}
    outcomes: [success, error]
    effects:
      success:
        - {instance: part, set: location, value: target}
        - {instance: part, set: joined_to, value: target}
  inspect:
    description: Inspect the object for an aspect (scratches, ...); outcome defect when found.
    inputs:
      object: {type: instance}
      aspect: {type: text, default: scratches}
    outputs:
      finding: {simulated: none, description: what the inspection found}
    outcomes: [success, defect, error]
    effects:
      success:
        - {instance: object, set: inspected_for, value: aspect}
      defect:
        - {instance: object, set: defect, value: finding}
