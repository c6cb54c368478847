id: glue_parts
description: >
  Glue a part to a target workpiece (thesis §7.5 step 5). The computation checks through the KB
  interface properties (Fig. 76) that the two fit; both are brought to the gluing station in
  parallel, glued there, and the result goes back to the worker.
callable: true
nodes:
  - id: start
    type: entry
    parameters:
      - name: part
        type: instance
        concepts: [GlueableEntity]
        ask: {en: "Which part should I glue?", de: "Welches Teil soll ich kleben?"}
      - name: target
        type: instance
        concepts: [GraspableEntity]
        ask: {en: "What should I glue it to?", de: "Worauf soll ich es kleben?"}
    templates:
      en:
        - "glue {part} to {target}"
        - "[please] glue [the|a|an] {part} (to|onto|on) [the|my] {target} [please]"
        - "(can|could) you glue [the|a|an] {part} (to|onto) [the|my] {target}"
        - "I need [the|a|an] {part} glued (to|onto) [the|my] {target}"
        - "stick [the|a|an] {part} (to|onto|on) [the|my] {target}"
        - "attach [the|a|an] {part} to [the|my] {target} with glue"
        - "glue [the|a|an] {part} on"
        - "{part} (on|onto) {target}"
        - "put [the|a|an] {part} on [the|my] {target} [and glue it]"
        - "would you please glue [the|a|an] {part} to [the|my] {target}"
        - "fix [the|a|an] {part} (to|onto) [the|my] {target} with glue"
        - "glue [the|a|an] {part} to my current workpiece"
        - "on [the|my] {target} glue [the|a|an] {part}"
        - "[the|my] {target} (needs|should get) [the|a|an] {part} [attached]"
        - "(bond|cement) [the|a|an] {part} (to|onto) [the|my] {target}"
        - "use glue to (attach|fix) [the|a|an] {part} to [the|my] {target}"
        - "(attach|fix|mount) [the|a|an] {part} (on|onto) [the|my] {target} (with|using) (glue|adhesive)"
      de:
        - "klebe {part} auf {target}"
        - "[bitte] kleb [das|den|die|ein|eine|einen] {part} (auf|an) [das|den|die|mein|meine] {target} [bitte]"
        - "(kannst|könntest) du [das|den|die|ein|eine|einen] {part} (auf|an) [das|den|die|mein|meine] {target} kleben"
        - "ich brauche [das|den|die|ein|eine|einen] {part} auf [das|den|die|mein|meine] {target} geklebt"
        - "befestige [das|den|die|ein|eine|einen] {part} mit Kleber an [dem|der|meinem|meiner] {target}"
        - "{part} auf {target}"
        - "kleb [das|den|die|ein|eine|einen] {part} drauf"
        - "setz [das|den|die|ein|eine|einen] {part} auf [das|den|die|mein|meine] {target} und kleb es fest"
        - "würdest du bitte [das|den|die|ein|eine|einen] {part} auf [das|den|die|mein|meine] {target} kleben"
        - "verklebe [das|den|die|ein|eine|einen] {part} mit [dem|der|meinem|meiner] {target}"
        - "kleb [das|den|die|ein|eine|einen] {part} auf mein aktuelles Werkstück"
        - "(kleb|klebe) [das|den|die|ein|eine|einen] {part} [bitte] (auf|an) [das|den|die|mein|meine] {target}"
        - "auf [das|den|die|mein|meine] {target} soll [das|der|die] {part} geklebt werden"
        - "verbinde [das|den|die] {part} mit [dem|der|meinem|meiner] {target} (mit Kleber|durch Kleben)"
        - "[das|der|die|mein|meine] {target} braucht [noch] [das|den|die|ein|eine|einen] {part}"
    next: check
  - id: check
    type: compute
    assign:
      - {var: station, value: "'yumi_cell'"}
      - {var: home, value: "'workbench'"}
      - {var: compatible, value: "fits(part, target)"}
    next: compatible_if
  - id: compatible_if
    type: if
    condition: compatible
    then: gather
    else: no_fit
  - id: no_fit
    type: say
    text: {en: "{part} does not fit {target}.", de: "{part} passt nicht zu {target}."}
    next: not_done
  - {id: not_done, type: end}
  - id: gather
    type: parallel
    next: glue
    branches:
      - name: part
        start: bring_part
        nodes:
          - {id: bring_part, type: call, task: move_object, args: {object: part, destination: station}, next: part_end}
          - {id: part_end, type: end}
      - name: target
        start: bring_target
        nodes:
          - {id: bring_target, type: call, task: move_object, args: {object: target, destination: station}, next: target_end}
          - {id: target_end, type: end}
  - id: glue
    type: robot
    skill: glue
    location: station
    inputs: {part: part, target: target}
    on: {success: turn, error: failed}
  - id: failed
    type: exception
    text: {en: "Gluing {part} to {target} failed.", de: "Das Kleben von {part} auf {target} ist fehlgeschlagen."}
  - {id: turn, type: turnover, next: back}
  - {id: back, type: call, task: move_object, args: {object: target, destination: home}, next: tell}
  - id: tell
    type: say
    text: {en: "{part} is glued to {target}.", de: "{part} ist auf {target} geklebt."}
    next: done
  - {id: done, type: end}
