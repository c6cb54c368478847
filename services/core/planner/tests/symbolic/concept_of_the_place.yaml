id: concept_of_the_place
description: "runs: 1 — every value of location_B is a Location: one answer for all"
free_variables:
  - {name: location_B, concepts: [Location]}
nodes:
  - id: start
    type: entry
    parameters:
      - {name: object, type: instance, concepts: [GraspableEntity]}
    next: where
  - {id: where, type: if, condition: "isa(location_B, 'Location') and exists(location_B)", then: look, else: done}
  - {id: look, type: robot, skill: inspect, location: location_B, inputs: {object: object}, on: {success: done, defect: done, error: done}}
  - {id: done, type: end}
