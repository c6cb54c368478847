id: order_of_places
description: "runs: 3 — location_B ordered as text: opaque, simulated per binding (1 + 2)"
free_variables:
  - {name: location_B, concepts: [Location]}
nodes:
  - id: start
    type: entry
    parameters:
      - {name: object, type: instance, concepts: [GraspableEntity]}
    next: where
  - {id: where, type: if, condition: "location_B < 'l'", then: look, else: done}
  - {id: look, type: robot, skill: inspect, location: location_B, inputs: {object: object}, on: {success: done, defect: done, error: done}}
  - {id: done, type: end}
