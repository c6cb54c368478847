id: hand_screws
description: >
  Hand the worker the screws that fit the current workpiece (thesis §7.5 step 3): the KB finds
  screws whose parameters fit the workpiece's screw holes (Fig. 76, green frame). The dialogue
  fills `target` with the session's current workpiece.
callable: true
nodes:
  - id: start
    type: entry
    parameters:
      - name: target
        type: instance
        concepts: [GraspableEntity]
        required: false
        ask: {en: "Which workpiece are the screws for?", de: "Für welches Werkstück sind die Schrauben?"}
    templates:
      en:
        - "hand me the appropriate screws"
        - "[please] (hand|give) me the (right|matching|appropriate|fitting) screws [for [the|my] {target}] [please]"
        - "I need [the] screws for [the|my] {target}"
        - "(can|could) you (bring|get|hand) me [the] (matching|fitting) screws"
        - "which screws fit [the|my] {target}"
        - "screws for [the|my] {target}"
        - "I need (screws|the screws)"
        - "get me screws that fit [the|my] {target}"
        - "(bring|fetch) [me] the screws [for this]"
        - "would you please hand me the screws for [the|my] {target}"
        - "screws please"
        - "which screws do I need for [the|my] {target}"
        - "what screws go with [the|my] {target}"
        - "(pass|give|get) me [the] (matching|fitting|right) screws for [the|my] {target}"
        - "[please] hand me screws for [the|my] {target}"
        - "I'm out of screws"
      de:
        - "gib mir die passenden Schrauben"
        - "[bitte] (gib|bring|reich) mir die (richtigen|passenden) Schrauben [für [das|den|die|mein|meine] {target}] [bitte]"
        - "ich brauche [die] Schrauben für [das|den|die|mein|meine] {target}"
        - "(kannst|könntest) du mir die passenden Schrauben bringen"
        - "welche Schrauben passen (zu|an) [dem|der|meinem|meiner] {target}"
        - "Schrauben für [das|den|die|mein|meine] {target}"
        - "ich brauche Schrauben"
        - "hol mir Schrauben die (zu|an) [dem|der|meinem|meiner] {target} passen"
        - "würdest du mir bitte die Schrauben für [das|den|die|mein|meine] {target} geben"
        - "Schrauben bitte"
        - "(reich|gib|bring|hol) mir [bitte] [die] (passenden|richtigen) Schrauben [für [das|den|die|mein|meine] {target}]"
        - "welche Schrauben brauche ich für [das|den|die|mein|meine] {target}"
        - "ich brauche [noch] Schrauben (für|zu) [das|den|die|mein|meine] {target}"
    next: known
  - id: known
    type: if
    condition: "target != null"
    then: find
    else: unknown
  - id: unknown
    type: say
    text: {en: "Which workpiece are the screws for?", de: "Für welches Werkstück sind die Schrauben?"}
    next: nothing
  - {id: nothing, type: end}
  - id: find
    type: compute
    assign:
      - {var: screws, value: "first(fitting(['WatchScrew'], target))"}
    next: found
  - id: found
    type: if
    condition: "screws != null"
    then: bring
    else: none_fit
  - id: none_fit
    type: say
    text: {en: "No screws in stock fit {target}.", de: "Keine Schrauben auf Lager passen zu {target}."}
    next: nothing
  - {id: bring, type: call, task: bring_object, args: {object: screws}, next: done}
  - {id: done, type: end}
