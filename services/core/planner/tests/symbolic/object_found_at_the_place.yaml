id: object_found_at_the_place
description: "runs: 2 — location_B may be any of the five places robots can move to and grab at; after the move the object is where location_B is (read back from the KB copy), and the way back compares that with the storage it came from: the storage is split off, one run stands for the other four"
free_variables:
  - {name: location_B, concepts: [Location]}
nodes:
  - id: start
    type: entry
    parameters:
      - {name: object, type: instance, concepts: [GraspableEntity]}
    next: remember
  - {id: remember, type: compute, assign: [{var: A, value: "location_of(object)"}], next: there}
  - {id: there, type: call, task: move_object, args: {object: object, destination: location_B}, next: now}
  - {id: now, type: compute, assign: [{var: here, value: "location_of(object)"}], next: same}
  - {id: same, type: if, condition: "here == location_B", then: back, else: lost}
  - {id: lost, type: exception, text: {en: "lost", de: "verloren"}}
  - {id: back, type: call, task: move_object, args: {object: object, destination: A}, next: done}
  - {id: done, type: end}
