id: inspect_object
description: >
  Inspect an object for an aspect (thesis Fig. 86): locate it, remember its place A, check that
  it can be inspected, move it to a place B where a robot can inspect, inspect, raise an
  exception on a defect, otherwise move it back to A. B is free: the planner binds it to a
  place where some robot offers the inspect skill.
callable: true
free_variables:
  - name: location_B
    concepts: [Location]
    description: where the inspection happens
nodes:
  - id: start
    type: entry
    parameters:
      - name: object
        type: instance
        concepts: [GraspableEntity]
        ask: {en: "Which object should I inspect?", de: "Welches Objekt soll ich prüfen?"}
      - name: aspect
        type: choice
        values: [scratches, dents, cracks, dust, fingerprints]
        required: false
        default: scratches
        ask: {en: "What should I check it for?", de: "Worauf soll ich es prüfen?"}
    templates:
      en:
        - "inspect {object}"
        - "[please] inspect [the] {object} [for {aspect}] [please]"
        - "(check|examine) [the] {object} for {aspect}"
        - "(can|could) you (inspect|check) [the] {object} [for {aspect}]"
        - "I need [the] {object} (inspected|checked) [for {aspect}]"
        - "(is|are) there {aspect} on [the] {object}"
        - "have a look at [the] {object}"
        - "does [the] {object} have {aspect}"
        - "quality check [of] [the] {object}"
        - "would you please check [the] {object} for {aspect}"
        - "{object} inspection"
        - "(examine|test|look over) [the] {object} [for {aspect}]"
        - "have a look at [the] {object} [and check for {aspect}]"
        - "check whether [the] {object} has [any] {aspect}"
        - "make sure [the] {object} has no {aspect}"
        - "is [the] {object} (damaged|okay|alright|fine)"
        - "(run|do) a quality check on [the] {object}"
        - "take a look at [the] {object} [for {aspect}]"
        - "see if [the] {object} (has|shows) [any] {aspect}"
        - "any {aspect} on [the] {object}"
      de:
        - "prüfe {object}"
        - "[bitte] (prüfe|kontrolliere|untersuche) [das|den|die] {object} [auf {aspect}] [bitte]"
        - "(kannst|könntest) du [das|den|die] {object} [auf {aspect}] (prüfen|kontrollieren)"
        - "ich brauche eine Prüfung (des|der) {object}"
        - "hat [das|der|die] {object} {aspect}"
        - "schau dir [das|den|die] {object} an"
        - "sind {aspect} auf [dem|der] {object}"
        - "Qualitätskontrolle [für] [das|den|die] {object}"
        - "würdest du bitte [das|den|die] {object} auf {aspect} prüfen"
        - "{object} prüfen"
        - "(prüf|kontrollier|untersuch|check) [mal] [das|den|die|mein|meine] {object} [auf {aspect}]"
        - "schau [mal] nach ob [das|der|die] {object} {aspect} hat"
        - "ist [das|der|die] {object} (beschädigt|in Ordnung)"
        - "(teste|begutachte) [das|den|die] {object} [auf {aspect}]"
        - "sieh dir [das|den|die] {object} [genau] an"
        - "gibt es {aspect} (am|an der|auf dem|auf der) {object}"
    next: locate
  - id: locate
    type: compute
    assign:
      - {var: A, value: "location_of(object)"}
    next: check
  - id: check
    type: if
    condition: "isa(object, 'InspectableEntity')"
    then: bring
    else: not_inspectable
  - id: not_inspectable
    type: exception
    text: {en: "{object} cannot be inspected.", de: "{object} kann nicht geprüft werden."}
  - {id: bring, type: call, task: move_object, args: {object: object, destination: location_B}, next: turn_1}
  - {id: turn_1, type: turnover, next: inspect}
  - id: inspect
    type: robot
    skill: inspect
    location: location_B
    inputs: {object: object, aspect: aspect}
    outputs: {finding: finding}
    on: {success: turn_2, defect: defect, error: failed}
  - id: defect
    type: exception
    text: {en: "{object} has {aspect}: {finding}.", de: "{object} hat {aspect}: {finding}."}
  - id: failed
    type: exception
    text: {en: "The inspection of {object} failed.", de: "Die Prüfung von {object} ist fehlgeschlagen."}
  - {id: turn_2, type: turnover, next: back}
  - {id: back, type: call, task: move_object, args: {object: object, destination: A}, next: done}
  - {id: done, type: end}
