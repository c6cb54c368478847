id: screw_object
description: >
  Screw a ball or cube to the workpiece, left/right/top/bottom of the piece added last. The
  dialogue resolves the grid cell by the snake rule (skipping occupied cells) and passes it as
  `grid_x`/`grid_y` (the KB's grid fields); `direction` is what the worker said.
callable: true
nodes:
  - id: start
    type: entry
    parameters:
      - name: object
        type: instance
        concepts: [GraspableEntity]
        ask: {en: "What should I screw to the workpiece?", de: "Was soll ich an das Werkstück schrauben?"}
      - name: direction
        type: choice
        values: [left, right, top, bottom]
        ask: {en: "Where should it go: left, right, top or bottom?", de: "Wohin soll es: links, rechts, oben oder unten?"}
      - name: grid_x
        type: number
        required: false
        description: column of the target cell (filled by the dialogue's snake rule)
        ask: {en: "In which column of the workpiece?", de: "In welcher Spalte des Werkstücks?"}
      - name: grid_y
        type: number
        required: false
        description: row of the target cell (filled by the dialogue's snake rule)
        ask: {en: "In which row of the workpiece?", de: "In welcher Zeile des Werkstücks?"}
    templates:
      en:
        - "screw {object} {direction}"
        - "[please] screw [the|a|an] {object} (to|on) the {direction} [please]"
        - "(can|could) you screw [the|a|an] {object} (to|on) the {direction} [side]"
        - "I need [the|a|an] {object} screwed on the {direction}"
        - "screw [the|a|an] {object} to the workpiece on the {direction}"
        - "attach [the|a|an] {object} {direction} with (screw|a screw)"
        - "{object} {direction}"
        - "put [the|a|an] {object} on the {direction} and screw it"
        - "screw it on the {direction}"
        - "would you please screw [the|a|an] {object} to the {direction}"
        - "(bolt|fasten|mount|fix) [the|a|an] {object} (on|to|at) the {direction} [of the workpiece] [with a screw|using screws]"
        - "screw [the|a|an] {object} (on|onto) the {direction} side"
        - "(bolt|fasten) [the|a|an] {object} {direction}"
      de:
        - "schrauben {object} {direction}"
        - "[bitte] schraub [das|den|die|ein|eine|einen] {object} {direction} an [bitte]"
        - "(kannst|könntest) du [das|den|die|ein|eine|einen] {object} {direction} anschrauben"
        - "ich brauche [das|den|die|ein|eine|einen] {object} {direction} angeschraubt"
        - "schraub [das|den|die|ein|eine|einen] {object} {direction} an das Werkstück"
        - "befestige [das|den|die|ein|eine|einen] {object} {direction} mit Schrauben"
        - "{object} {direction}"
        - "setz [das|den|die|ein|eine|einen] {object} {direction} dran und schraub es fest"
        - "schraub es {direction} an"
        - "würdest du bitte [das|den|die|ein|eine|einen] {object} {direction} anschrauben"
        - "(verschraube|befestige) [das|den|die] {object} {direction} [mit einer Schraube|mit Schrauben]"
        - "[bitte] [das|den|die] {object} {direction} (anschrauben|festschrauben)"
        - "schraub [das|den|die] {object} auf der {direction} Seite fest"
    next: prepare
  - id: prepare
    type: compute
    assign:
      - {var: workpiece, value: "first(instances_of('Workpiece'))"}
      - {var: at, value: "'workbench'"}
    next: has_workpiece
  - {id: has_workpiece, type: if, condition: "workpiece != null", then: fetch, else: no_workpiece}
  - id: no_workpiece
    type: exception
    text: {en: "There is no workpiece on the workbench.", de: "Es liegt kein Werkstück auf der Werkbank."}
  - {id: fetch, type: call, task: move_object, args: {object: object, destination: at}, next: turn}
  - {id: turn, type: turnover, next: join}
  - id: join
    type: robot
    skill: screw
    location: at
    inputs: {part: object, target: workpiece, grid_x: grid_x, grid_y: grid_y}
    on: {success: tell, error: failed}
  - id: failed
    type: exception
    text: {en: "I could not screw {object}.", de: "Ich konnte {object} nicht schrauben."}
  - id: tell
    type: say
    text: {en: "{object} is screwed on the {direction}.", de: "{object} ist {direction} angeschraubt."}
    next: done
  - {id: done, type: end}
