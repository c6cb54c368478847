id: follow_person
description: Go to a member of the family and follow them around.
callable: true
nodes:
  - id: start
    type: entry
    parameters:
      - name: person
        type: instance
        concepts: [Person]
        ask: {en: "Whom should I follow?", de: "Wem soll ich folgen?"}
    templates:
      en:
        - "follow {person}"
        - "[please] follow {person} [please]"
        - "(can|could|would) you [please] follow {person}"
        - "go (with|after) {person}"
        - "stay with {person}"
        - "keep an eye on {person}"
        - "accompany {person}"
      de:
        - "folge {person}"
        - "[bitte] (folge|folg) [mal] {person} [bitte]"
        - "(kannst|könntest|würdest) du [bitte] {person} folgen"
        - "geh mit {person} mit"
        - "bleib bei {person}"
        - "pass auf {person} auf"
        - "begleite {person}"
    next: locate
  - id: locate
    type: compute
    assign:
      - {var: A, value: "location_of(person)"}
    next: known
  - {id: known, type: if, condition: "A != null", then: go, else: unknown}
  - id: unknown
    type: say
    text: {en: "I don't know where {person} is.", de: "Ich weiß nicht, wo {person} ist."}
    next: done
  - {id: go, type: robot, skill: move, location: A, on: {success: follow, navigation_error: stuck, error: stuck}}
  - id: follow
    type: robot
    skill: follow
    location: A
    inputs: {person: person}
    on: {success: stopped, lost: lost, error: stuck}
  - id: lost
    type: say
    text: {en: "I lost sight of {person}.", de: "Ich habe {person} aus den Augen verloren."}
    next: done
  - id: stuck
    type: exception
    text: {en: "I could not follow {person}.", de: "Ich konnte {person} nicht folgen."}
  - id: stopped
    type: say
    text: {en: "I followed {person}.", de: "Ich bin {person} gefolgt."}
    next: done
  - {id: done, type: end}
