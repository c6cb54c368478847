id: compare_with_a_place
description: "runs: 2 — location_B compared with the Kuka cell, one of its values: that value is split off"
free_variables:
  - {name: location_B, concepts: [Location]}
nodes:
  - id: start
    type: entry
    parameters:
      - {name: object, type: instance, concepts: [GraspableEntity]}
    next: where
  - {id: where, type: if, condition: "location_B == 'kuka_cell'", then: look, else: bring}
  - {id: bring, type: call, task: move_object, args: {object: object, destination: location_B}, next: look}
  - {id: look, type: robot, skill: inspect, location: location_B, inputs: {object: object}, on: {success: done, defect: done, error: done}}
  - {id: done, type: end}
