id: inspect_object
description: Go to an object and check it (is the cup clean, is the glass empty, is the phone charged).
callable: true
nodes:
  - id: start
    type: entry
    parameters:
      - name: object
        type: instance
        concepts: [InspectableEntity]
        ask: {en: "What should I check?", de: "Was soll ich nachschauen?"}
      - name: aspect
        type: choice
        values: [clean, empty, broken, charged]
        required: false
        default: clean
        ask: {en: "What should I check it for: clean, empty or broken?", de: "Worauf soll ich achten: sauber, leer oder kaputt?"}
    templates:
      en:
        - "inspect {object}"
        - "[please] (check|inspect|look at) [the|my] {object} [please]"
        - "(check|see) (if|whether) [the|my] {object} is {aspect}"
        - "is [the|my] {object} {aspect}"
        - "(can|could) you check (if|whether) [the|my] {object} is {aspect}"
        - "(can|could) you (check|look at) [the|my] {object}"
        - "have a look (at|whether) [the|my] {object} [is {aspect}]"
        - "is there anything wrong with [the|my] {object}"
        - "check [the|my] {object} for {aspect}"
      de:
        - "prüfe {object}"
        - "[bitte] (prüf|prüfe|kontrollier|check) [mal] [das|den|die|mein|meine|meinen] {object} [bitte]"
        - "schau [mal] nach ob [das|der|die|mein|meine] {object} {aspect} ist"
        - "ist [das|der|die|mein|meine] {object} {aspect}"
        - "(kannst|könntest) du [mal] nachschauen ob [das|der|die|mein|meine] {object} {aspect} ist"
        - "(kannst|könntest) du [das|den|die|mein|meine|meinen] {object} (prüfen|kontrollieren|anschauen)"
        - "schau dir [mal] [das|den|die|mein|meine|meinen] {object} an"
        - "ist mit [dem|der|meinem|meiner] {object} alles in Ordnung"
    next: locate
  - id: locate
    type: compute
    assign:
      - {var: A, value: "location_of(object)"}
    next: known
  - {id: known, type: if, condition: "A != null", then: go, else: unknown}
  - id: unknown
    type: exception
    text: {en: "I don't know where {object} is.", de: "Ich weiß nicht, wo {object} ist."}
  - {id: go, type: robot, skill: move, location: A, on: {success: inspect, navigation_error: stuck, error: stuck}}
  - id: inspect
    type: robot
    skill: inspect
    location: A
    inputs: {object: object, aspect: aspect}
    outputs: {finding: finding}
    on: {success: fine, defect: defect, error: stuck}
  - id: stuck
    type: exception
    text: {en: "I could not check {object}.", de: "Ich konnte {object} nicht prüfen."}
  - id: fine
    type: say
    text: {en: "I checked {object} ({aspect}): {finding}.", de: "Ich habe {object} geprüft ({aspect}): {finding}."}
    next: done
  - id: defect
    type: say
    text: {en: "{object} is not {aspect}: {finding}.", de: "{object} ist nicht {aspect}: {finding}."}
    next: done
  - {id: done, type: end}
