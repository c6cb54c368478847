id: open_object
description: Open a door, window, drawer, curtain or appliance.
callable: true
nodes:
  - id: start
    type: entry
    parameters:
      - name: object
        type: instance
        concepts: [OpenableEntity]
        ask: {en: "What should I open?", de: "Was soll ich öffnen?"}
    templates:
      en:
        - "open {object}"
        - "[please] open [the|my] {object} [please]"
        - "(can|could|would) you [please] open [the|my] {object}"
        - "open up [the] {object}"
        - "let some (air|fresh air) in open the {object}"
        - "I want [the] {object} open"
        - "it is (stuffy|hot) in here open the {object}"
      de:
        - "öffne {object}"
        - "[bitte] öffne [mal] [das|den|die|mein|meine] {object} [bitte]"
        - "mach [bitte] [mal] [das|den|die] {object} auf"
        - "(kannst|könntest|würdest) du [bitte] [das|den|die] {object} (öffnen|aufmachen)"
        - "ich möchte [das|den|die] {object} offen haben"
        - "es ist stickig mach [das|den|die] {object} auf"
        - "zieh [bitte] [das|den|die] {object} auf"
    next: locate
  - id: locate
    type: compute
    assign:
      - {var: A, value: "location_of(object)"}
    next: where
  # A fridge or dishwasher is a place itself and has no `location`: go to it.
  - {id: where, type: if, condition: "A != null", then: state, else: itself}
  - {id: itself, type: if, condition: "isa(object, 'Location')", then: self_place, else: unknown}
  - {id: self_place, type: compute, assign: [{var: A, value: "object"}], next: state}
  - id: unknown
    type: exception
    text: {en: "I don't know where {object} is.", de: "Ich weiß nicht, wo {object} ist."}
  - {id: state, type: if, condition: "object.open_state == 'open'", then: already, else: go}
  - id: already
    type: say
    text: {en: "{object} is already open.", de: "{object} ist schon offen."}
    next: done
  - {id: go, type: robot, skill: move, location: A, on: {success: act, navigation_error: stuck, error: stuck}}
  - {id: act, type: robot, skill: open, location: A, inputs: {object: object}, on: {success: ok, blocked: blocked, error: stuck}}
  - id: blocked
    type: exception
    text: {en: "{object} is stuck, I cannot open it.", de: "{object} klemmt, ich kann es nicht öffnen."}
  - id: stuck
    type: exception
    text: {en: "I could not open {object}.", de: "Ich konnte {object} nicht öffnen."}
  - id: ok
    type: say
    text: {en: "{object} is open now.", de: "{object} ist jetzt offen."}
    next: done
  - {id: done, type: end}
