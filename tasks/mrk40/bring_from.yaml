id: bring_from
description: >
  Bring an object that the worker says is at `from` (thesis §6.2.2: the simulation notices "that
  an object is requested from a position where it is not located"). When the KB knows the object
  elsewhere, the task ends in the exception `not_at_location` before any robot moves; its sentence
  names the object, where the worker said (`expected`) and where it is (`actual`), which the
  planner passes on as the refusal's data. Otherwise it is bring_object's fetch.
callable: false
nodes:
  - id: start
    type: entry
    parameters:
      - name: object
        type: instance
        concepts: [GraspableEntity]
        ask: {en: "What should I bring you?", de: "Was soll ich dir bringen?"}
      - name: from
        type: location
        concepts: [Location]
        ask: {en: "Where is it now?", de: "Wo ist es jetzt?"}
    next: locate
  - id: locate
    type: compute
    assign:
      - {var: here, value: "default(context('worker_location'), 'workbench')"}
      - {var: A, value: "location_of(object)"}
    next: where_said
  - id: where_said
    type: if
    condition: "A == from"
    then: fetch
    else: said_elsewhere
  - id: said_elsewhere
    type: compute
    assign:
      - {var: expected, value: from}
      - {var: actual, value: A}
    next: not_at_location
  - id: not_at_location
    type: exception
    text:
      en: "The {object} is not in the {expected}, it is at the {actual}."
      de: "{object} ist nicht im Bereich {expected}, sondern im Bereich {actual}."
  - {id: fetch, type: call, task: move_object, args: {object: object, destination: here}, next: arrived}
  - id: arrived
    type: say
    text: {en: "Here is {object}.", de: "Hier ist {object}."}
    next: done
  - {id: done, type: end}
