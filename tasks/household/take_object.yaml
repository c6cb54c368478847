id: take_object
description: Take an object to a member of the family, wherever they are.
callable: true
nodes:
  - id: start
    type: entry
    parameters:
      - name: object
        type: instance
        concepts: [GraspableEntity]
        ask: {en: "What should I take there?", de: "Was soll ich hinbringen?"}
      - name: person
        type: instance
        concepts: [Person]
        ask: {en: "Who should get it?", de: "Wer soll es bekommen?"}
    templates:
      en:
        - "take {object} to {person}"
        - "[please] (take|bring|carry) [the|a|an|some|my] {object} to {person} [please]"
        - "(can|could|would) you (take|bring) [the|a|an|some] {object} to {person}"
        - "(give|hand) {person} [the|a|an|some] {object}"
        - "(give|hand) [the|a|an|some] {object} to {person}"
        - "(bring|take) {person} [the|a|an|some|her|his] {object}"
        - "{person} needs [the|a|an|some|her|his] {object}"
        - "{person} wants [the|a|an|some|her|his] {object}"
        - "{object} for {person} [please]"
      de:
        - "bring {object} zu {person}"
        - "[bitte] (bring|trag) [das|den|die|ein|eine|einen] {object} (zu|zum|zur) {person} [bitte]"
        - "(kannst|könntest|würdest) du [das|den|die|ein|eine|einen] {object} (zu|zum|zur) {person} bringen"
        - "bring {person} [das|den|die|ein|eine|einen|seine|seinen|ihre|ihren] {object}"
        - "gib {person} [das|den|die|ein|eine|einen|seine|seinen|ihre|ihren] {object}"
        - "{person} braucht [das|den|die|ein|eine|einen|seine|seinen|ihre|ihren] {object}"
        - "{person} möchte [das|den|die|ein|eine|einen|seine|seinen|ihre|ihren] {object}"
        - "[das|den|die] {object} für {person} [bitte]"
    next: locate
  - id: locate
    type: compute
    assign:
      - {var: B, value: "location_of(person)"}
    next: known
  - {id: known, type: if, condition: "B != null", then: fetch, else: nowhere}
  - id: nowhere
    type: say
    text: {en: "I don't know where {person} is.", de: "Ich weiß nicht, wo {person} ist."}
    next: done
  - id: fetch
    type: call
    task: move_object
    args: {object: object, destination: B}
    on_exception: failed
    exception_var: problem
    next: arrived
  - id: failed
    type: say
    text: {en: "I could not take {object} to {person}: {problem}", de: "Ich konnte {object} nicht zu {person} bringen: {problem}"}
    next: done
  - id: arrived
    type: say
    text: {en: "{person}, here is {object}.", de: "{person}, hier ist {object}."}
    next: done
  - {id: done, type: end}
