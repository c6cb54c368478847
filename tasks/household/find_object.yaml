id: find_object
description: Where is X? The robot goes where the KB last knew the object and looks.
callable: true
nodes:
  - id: start
    type: entry
    parameters:
      - name: object
        type: instance
        concepts: [ObjectEntity]
        ask: {en: "What are you looking for?", de: "Was suchst du?"}
    templates:
      en:
        - "find {object}"
        - "[please] (find|look for|search for) [the|a|an|my] {object} [please]"
        - "where is [the|a|an|my] {object}"
        - "where (is|are) [the|my] {object}"
        - "where did I (put|leave) [the|my] {object}"
        - "(can|could) you (find|look for) [the|my] {object}"
        - "have you seen [the|my] {object}"
        - "I can't find [the|my] {object}"
        - "I'm looking for [the|my] {object}"
        - "do you know where [the|my] {object} (is|are)"
      de:
        - "finde {object}"
        - "[bitte] (finde|such|suche) [das|den|die|mein|meine|meinen] {object} [bitte]"
        - "wo ist [das|der|die|mein|meine] {object}"
        - "wo sind [die|meine] {object}"
        - "wo hab ich [das|den|die|mein|meine|meinen] {object} (hingelegt|gelassen)"
        - "(kannst|könntest) du [das|den|die|mein|meine|meinen] {object} (finden|suchen)"
        - "hast du [das|den|die|mein|meine|meinen] {object} gesehen"
        - "ich finde [das|den|die|mein|meine|meinen] {object} nicht"
        - "ich suche [das|den|die|mein|meine|meinen] {object}"
        - "weißt du wo [das|der|die|mein|meine] {object} (ist|sind)"
    next: locate
  - id: locate
    type: compute
    assign:
      - {var: A, value: "location_of(object)"}
    next: known
  - {id: known, type: if, condition: "A != null", then: go, else: unknown}
  - id: unknown
    type: say
    text: {en: "I have no idea where {object} is.", de: "Ich habe keine Ahnung, wo {object} ist."}
    next: done
  - {id: go, type: robot, skill: move, location: A, on: {success: look, navigation_error: stuck, error: stuck}}
  - id: look
    type: robot
    skill: look
    location: A
    inputs: {object: object}
    on: {success: seen, not_found: missing, error: stuck}
  - id: stuck
    type: exception
    text: {en: "I could not go and look for {object}.", de: "Ich konnte nicht nach {object} schauen."}
  - id: seen
    type: say
    text: {en: "{object} is at the {A}.", de: "{object} ist bei {A}."}
    next: done
  - id: missing
    type: say
    text: {en: "{object} is not at the {A} any more.", de: "{object} ist nicht mehr bei {A}."}
    next: done
  - {id: done, type: end}
