id: paint_object
description: Paint a ball or cube (they exist only in black in the warehouse) and bring it to the workbench.
callable: true
nodes:
  - id: start
    type: entry
    parameters:
      - name: object
        type: instance
        concepts: [PaintableEntity]
        ask: {en: "What should I paint?", de: "Was soll ich anmalen?"}
      - name: colour
        type: choice
        values: [red, green, blue, yellow, white, black, grey]
        ask: {en: "Which colour?", de: "In welcher Farbe?"}
    templates:
      en:
        - "paint {object} {colour}"
        - "[please] paint [the|a|an] {object} {colour} [please]"
        - "(can|could) you paint [the|a|an] {object} [in] {colour}"
        - "I need [a|an|the] {colour} {object}"
        - "make [the|a|an] {object} {colour}"
        - "colour [the|a|an] {object} {colour}"
        - "bring me a {colour} {object}"
        - "{colour} {object} please"
        - "I want the {object} to be {colour}"
        - "would you please paint [the|a|an] {object} in {colour}"
        - "(spray|coat|turn|dye) [the|a|an] {object} {colour} [please]"
        - "the {object} should be [coloured|painted] {colour}"
        - "give [the|a|an] {object} a {colour} (coat|finish) [of paint]"
        - "I'd like the {object} in {colour}"
        - "paint it {colour}"
      de:
        - "male {object} {colour} an"
        - "[bitte] mal [das|den|die|ein|eine|einen] {object} {colour} an [bitte]"
        - "(kannst|könntest) du [das|den|die|ein|eine|einen] {object} {colour} (anmalen|lackieren)"
        - "ich brauche [ein|eine|einen] {colour} {object}"
        - "färbe [das|den|die|ein|eine|einen] {object} {colour}"
        - "lackiere [das|den|die|ein|eine|einen] {object} [in] {colour}"
        - "bring mir [ein|eine|einen] {colour} {object}"
        - "{object} in {colour} bitte"
        - "ich möchte [das|den|die] {object} in {colour}"
        - "würdest du bitte [das|den|die|ein|eine|einen] {object} {colour} anmalen"
        - "(streich|lackier|färb) [das|den|die] {object} {colour} [an]"
        - "[das|der|die] {object} soll {colour} (sein|werden)"
        - "ich hätte [das|den|die] {object} gerne (in|in der Farbe) {colour}"
        - "bitte [das|den|die] {object} {colour} (anmalen|lackieren|streichen)"
    next: to_paint
  - {id: to_paint, type: call, task: move_object, args: {object: object, destination: "'paint_station'"}, next: turn_1}
  - {id: turn_1, type: turnover, next: paint}
  - {id: paint, type: robot, skill: paint, location: "'paint_station'", inputs: {object: object, colour: colour}, on: {success: turn_2, error: failed}}
  - {id: turn_2, type: turnover, next: back}
  - id: failed
    type: exception
    text: {en: "Painting {object} failed.", de: "Das Anmalen von {object} ist fehlgeschlagen."}
  - {id: back, type: call, task: move_object, args: {object: object, destination: "'workbench'"}, next: tell}
  - id: tell
    type: say
    text: {en: "Here is {object} in {colour}.", de: "Hier ist {object} in {colour}."}
    next: done
  - {id: done, type: end}
