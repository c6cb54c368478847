# Skills of the household robots. `robot` is the robot that acted, `location` the
# robot node's location. An object a robot holds or carries on its tray has
# location = the robot and follows it.
skills:
  move:
    description: Drive to the location.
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
    description: Put the held object on the robot's tray.
    inputs:
      object: {type: instance}
    outcomes: [success, error]
    effects:
      success:
        - {instance: object, set: location, value: robot}
  inspect:
    description: Look closely at the object for an aspect (clean, empty, broken, charged).
    inputs:
      object: {type: instance}
      aspect: {type: text, default: clean}
    outputs:
      finding: {simulated: fine, description: what the robot saw}
    outcomes: [success, defect, error]
    effects:
      success:
        - {instance: object, set: inspected_for, value: aspect}
      defect:
        - {instance: object, set: defect, value: finding}
  look:
    description: Look around the location with the camera for the object.
    inputs:
      object: {type: instance}
    outcomes: [success, not_found, error]
    effects:
      success:
        - {instance: object, set: seen_at, value: location}
  open:
    description: Open a door, window, drawer, curtain or appliance at the location.
    inputs:
      object: {type: instance}
    outcomes: [success, blocked, error]
    effects:
      success:
        - {instance: object, set: open_state, value: "'open'"}
  close:
    description: Close it.
    inputs:
      object: {type: instance}
    outcomes: [success, blocked, error]
    effects:
      success:
        - {instance: object, set: open_state, value: "'closed'"}
  switch_on:
    description: Switch a device on (press its button or over the home network).
    inputs:
      object: {type: instance}
    outcomes: [success, error]
    effects:
      success:
        - {instance: object, set: power, value: "'on'"}
  switch_off:
    description: Switch a device off.
    inputs:
      object: {type: instance}
    outcomes: [success, error]
    effects:
      success:
        - {instance: object, set: power, value: "'off'"}
  follow:
    description: Follow the person (starting where they are) until they say stop; ends where they are.
    inputs:
      person: {type: instance}
    outcomes: [success, lost, error]
    effects:
      success:
        - {instance: robot, set: location, value: location}
