id: compare_outside_the_domain
description: "runs: 1 — location_B compared with the shipping table, where nobody inspects: unequal under every binding"
free_variables:
  - {name: location_B, concepts: [Location]}
nodes:
  - id: start
    type: entry
    parameters:
      - {name: object, type: instance, concepts: [GraspableEntity]}
    next: where
  - {id: where, type: if, condition: "location_B != 'shipping'", then: look, else: done}
  - {id: look, type: robot, skill: inspect, location: location_B, inputs: {object: object}, on: {success: done, defect: done, error: done}}
  - {id: done, type: end}
