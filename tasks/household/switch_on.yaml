id: switch_on
description: Switch a light or device on (the robot goes there and presses the switch, or uses the home network).
callable: true
nodes:
  - id: start
    type: entry
    parameters:
      - name: device
        type: instance
        concepts: [SwitchableEntity]
        ask: {en: "What should I switch on?", de: "Was soll ich einschalten?"}
    templates:
      en:
        - "switch on {device}"
        - "[please] (switch|turn) on [the|my] {device} [please]"
        - "[please] (switch|turn) [the|my] {device} on [please]"
        - "(can|could|would) you [please] (switch|turn) on [the|my] {device}"
        - "(can|could|would) you [please] (switch|turn) [the|my] {device} on"
        - "[please] put [the] {device} on"
        - "(light|lights) on in the {device}"
        - "it is (too dark|dark) in here switch on the {device}"
        - "I want to watch [the] {device}"
        - "start the {device}"
      de:
        - "schalte {device} ein"
        - "[bitte] (schalt|schalte|mach) [mal] [das|den|die] {device} (an|ein) [bitte]"
        - "(kannst|könntest|würdest) du [bitte] [mal] [das|den|die] {device} (anmachen|einschalten|anschalten)"
        - "[das|den|die] {device} (an|ein) [bitte]"
        - "es ist zu dunkel mach [das|den|die] {device} an"
        - "starte [das|den|die] {device}"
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
  - {id: state, type: if, condition: "device.power == 'on'", then: already, else: go}
  - id: already
    type: say
    text: {en: "{device} is already on.", de: "{device} ist schon an."}
    next: done
  - {id: go, type: robot, skill: move, location: A, on: {success: act, navigation_error: stuck, error: stuck}}
  - {id: act, type: robot, skill: switch_on, location: A, inputs: {object: device}, on: {success: ok, error: stuck}}
  - id: stuck
    type: exception
    text: {en: "I could not switch {device} on.", de: "Ich konnte {device} nicht einschalten."}
  - id: ok
    type: say
    text: {en: "{device} is on now.", de: "{device} ist jetzt an."}
    next: done
  - {id: done, type: end}
