id: switch_off
description: Switch a light or device off (the robot goes there and presses the switch, or uses the home network).
callable: true
nodes:
  - id: start
    type: entry
    parameters:
      - name: device
        type: instance
        concepts: [SwitchableEntity]
        ask: {en: "What should I switch off?", de: "Was soll ich ausschalten?"}
    templates:
      en:
        - "switch off {device}"
        - "[please] (switch|turn) off [the|my] {device} [please]"
        - "[please] (switch|turn) [the|my] {device} off [please]"
        - "(can|could|would) you [please] (switch|turn) off [the|my] {device}"
        - "(can|could|would) you [please] (switch|turn) [the|my] {device} off"
        - "[please] shut [the] {device} off"
        - "it is too (bright|loud) switch off the {device}"
        - "nobody is watching turn off the {device}"
        - "stop the {device}"
      de:
        - "schalte {device} aus"
        - "[bitte] (schalt|schalte|mach) [mal] [das|den|die] {device} aus [bitte]"
        - "(kannst|könntest|würdest) du [bitte] [mal] [das|den|die] {device} (ausmachen|ausschalten|abschalten)"
        - "[das|den|die] {device} aus [bitte]"
        - "es ist zu (hell|laut) mach [das|den|die] {device} aus"
        - "stopp [das|den|die] {device}"
    next: locate
  - id: locate
    type: compute
    assign:
      - {var: A, value: "location_of(device)"}
    next: where
  # A fridge or dishwasher is a place itself and has no `location`: go to it.
  - {id: where, type: if, condition: "A != null", then: state, else: itself}
  - {id: itself, type: if, condition: "isa(device, 'Location')", then: self_place, else: unknown}
  - {id: self_place, type: compute, assign: [{var: A, value: "device"}], next: state}
  - id: unknown
    type: exception
    text: {en: "I don't know where {device} is.", de: "Ich weiß nicht, wo {device} ist."}
  - {id: state, type: if, condition: "device.power == 'off'", then: already, else: go}
  - id: already
    type: say
    text: {en: "{device} is already off.", de: "{device} ist schon aus."}
    next: done
  - {id: go, type: robot, skill: move, location: A, on: {success: act, navigation_error: stuck, error: stuck}}
  - {id: act, type: robot, skill: switch_off, location: A, inputs: {object: device}, on: {success: ok, error: stuck}}
  - id: stuck
    type: exception
    text: {en: "I could not switch {device} off.", de: "Ich konnte {device} nicht ausschalten."}
  - id: ok
    type: say
    text: {en: "{device} is off now.", de: "{device} ist jetzt aus."}
    next: done
  - {id: done, type: end}
