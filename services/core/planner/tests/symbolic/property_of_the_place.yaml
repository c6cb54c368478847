id: property_of_the_place
description: "runs: 3 — a property of location_B decides a branch and differs between the places: opaque"
free_variables:
  - {name: location_B, concepts: [Location]}
nodes:
  - id: start
    type: entry
    parameters:
      - {name: object, type: instance, concepts: [GraspableEntity]}
    next: number
  - {id: number, type: compute, assign: [{var: n, value: "prop(location_B, 'number')"}], next: where}
  - {id: where, type: if, condition: "n > 2", then: look, else: done}
  - {id: look, type: robot, skill: inspect, location: location_B, inputs: {object: object}, on: {success: done, defect: done, error: done}}
  - {id: done, type: end}
