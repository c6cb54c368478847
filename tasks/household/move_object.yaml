id: move_object
description: >
  Basic task (not callable): one robot drives to the object, picks it up, puts it on its tray,
  drives to the destination and puts it down there.
callable: false
nodes:
  - id: start
    type: entry
    parameters:
      - {name: object, type: instance, concepts: [GraspableEntity]}
      - {name: destination, type: location, concepts: [Location]}
    next: locate
  - id: locate
    type: compute
    assign:
      - {var: A, value: "location_of(object)"}
    next: found
  - {id: found, type: if, condition: "A != null", then: there, else: lost}
  - id: lost
    type: exception
    text: {en: "I don't know where {object} is.", de: "Ich weiß nicht, wo {object} ist."}
  - {id: there, type: if, condition: "A == destination", then: done, else: go}
  - {id: go, type: robot, skill: move, location: A, on: {success: grab, navigation_error: nav, error: failed}}
  - {id: grab, type: robot, skill: grab, location: A, inputs: {object: object}, on: {success: store, error: failed}}
  - {id: store, type: robot, skill: store, location: A, inputs: {object: object}, on: {success: carry, error: failed}}
  - {id: carry, type: robot, skill: move, location: destination, on: {success: place, navigation_error: nav, error: failed}}
  - {id: place, type: robot, skill: grab, location: destination, inputs: {object: object, mode: "'place'"}, on: {success: done, error: failed}}
  - id: nav
    type: exception
    text: {en: "The robot could not get through. Is a door closed?", de: "Der Roboter kommt nicht durch. Ist eine Tür zu?"}
  - id: failed
    type: exception
    text: {en: "Moving {object} did not work.", de: "{object} konnte ich nicht umräumen."}
  - {id: done, type: end}
