id: move_object
description: Basic task — one robot fetches an object and puts it down at a destination.
nodes:
  - id: start
    type: entry
    parameters:
      - {name: object, type: instance, concepts: [GraspableEntity]}
      - {name: destination, type: location}
    next: locate
  - id: locate
    type: compute
    assign:
      - {var: A, value: "location_of(object)"}
    next: there
  - {id: there, type: if, condition: "A == destination", then: done, else: go}
  - {id: go, type: robot, skill: move, location: A, on: {success: grab, other: failed}}
  - {id: grab, type: robot, skill: grab, location: A, inputs: {object: object}, on: {success: store, error: failed}}
  - {id: store, type: robot, skill: store, location: A, inputs: {object: object}, on: {success: carry, error: failed}}
  - {id: carry, type: robot, skill: move, location: destination, on: {success: place, other: failed}}
  - {id: place, type: robot, skill: grab, location: destination, inputs: {object: object, mode: "'place'"}, on: {success: done, error: failed}}
  - id: failed
    type: exception
    text: {en: "Moving {object} failed.", de: "Das Bewegen von {object} ist fehlgeschlagen."}
  - {id: done, type: end}
