id: close_object
description: Close a door, window, drawer, curtain or appliance.
callable: true
nodes:
  - id: start
    type: entry
    parameters:
      - name: object
        type: instance
        concepts: [OpenableEntity]
        ask: {en: "What should I close?", de: "Was soll ich schließen?"}
    templates:
      en:
        - "close {object}"
        - "[please] (close|shut) [the|my] {object} [please]"
        - "(can|could|would) you [please] (close|shut) [the|my] {object}"
        - "[please] draw the {object}"
        - "I want [the] {object} (closed|shut)"
        - "it is (cold|draughty) in here close the {object}"
      de:
        - "schließe {object}"
        - "[bitte] (schließ|schließe) [das|den|die|mein|meine] {object} [bitte]"
        - "mach [bitte] [mal] [das|den|die] {object} zu"
        - "(kannst|könntest|würdest) du [bitte] [das|den|die] {object} (schließen|zumachen)"
        - "ich möchte [das|den|die] {object} zu haben"
        - "es zieht mach [das|den|die] {object} zu"
        - "zieh [bitte] [das|den|die] {object} zu"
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
  - {id: state, type: if, condition: "object.open_state == 'closed'", then: already, else: go}
  - id: already
    type: say
    text: {en: "{object} is already closed.", de: "{object} ist schon zu."}
    next: done
  - {id: go, type: robot, skill: move, location: A, on: {success: act, navigation_error: stuck, error: stuck}}
  - {id: act, type: robot, skill: close, location: A, inputs: {object: object}, on: {success: ok, blocked: blocked, error: stuck}}
  - id: blocked
    type: exception
    text: {en: "{object} is stuck, I cannot close it.", de: "{object} klemmt, ich kann es nicht schließen."}
  - id: stuck
    type: exception
    text: {en: "I could not close {object}.", de: "Ich konnte {object} nicht schließen."}
  - id: ok
    type: say
    text: {en: "{object} is closed now.", de: "{object} ist jetzt zu."}
    next: done
  - {id: done, type: end}
