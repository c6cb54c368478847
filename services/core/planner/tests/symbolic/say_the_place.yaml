id: say_the_place
description: "runs: 3 — location_B said by its label, which differs per place: opaque"
free_variables:
  - {name: location_B, concepts: [Location]}
nodes:
  - id: start
    type: entry
    parameters:
      - {name: object, type: instance, concepts: [GraspableEntity]}
    next: tell
  - {id: tell, type: say, text: {en: "I inspect {object} at {location_B}.", de: "Ich prüfe {object} bei {location_B}."}, next: look}
  - {id: look, type: robot, skill: inspect, location: location_B, inputs: {object: object}, on: {success: done, defect: done, error: done}}
  - {id: done, type: end}
