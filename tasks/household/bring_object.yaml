id: bring_object
description: Bring an object to the person asking (their room, else the living room).
callable: true
nodes:
  - id: start
    type: entry
    parameters:
      - name: object
        type: instance
        concepts: [GraspableEntity]
        ask: {en: "What should I bring you?", de: "Was soll ich dir bringen?"}
    templates:
      en:
        - "bring me {object}"
        - "[please] bring me [the|a|an|some|my] {object} [please]"
        - "(can|could|would) you (bring|get|fetch) me [the|a|an|some|my] {object} [please]"
        - "(get|fetch|grab) [me] [the|a|an|some|my] {object} [please]"
        - "(hand|pass|give) me [the|a|an|some|my] {object} [please]"
        - "I need [the|a|an|some|my] {object}"
        - "I (want|would like|'d like) [the|a|an|some|my] {object}"
        - "I could use [a|an|some|my] {object}"
        - "{object} please"
        - "[please] bring [the|a|an|some|my] {object} (here|over here|to me)"
        - "could I have [the|a|an|some|my] {object} [please]"
        - "I'm thirsty bring me [a|an|some] {object}"
        - "go and get [the|a|an|some|my] {object} [for me]"
      de:
        - "bring mir {object}"
        - "[bitte] bring mir [mal] [das|den|die|ein|eine|einen|mein|meine|meinen] {object} [bitte]"
        - "(kannst|könntest|würdest) du mir [bitte] [mal] [das|den|die|ein|eine|einen|mein|meine|meinen] {object} (bringen|holen|geben)"
        - "hol mir [bitte] [mal] [das|den|die|ein|eine|einen|mein|meine|meinen] {object}"
        - "gib mir [bitte] [mal] [das|den|die|ein|eine|einen|mein|meine|meinen] {object}"
        - "ich brauche [das|den|die|ein|eine|einen|mein|meine|meinen] {object}"
        - "ich hätte (gern|gerne) [das|den|die|ein|eine|einen|mein|meine|meinen] {object}"
        - "ich möchte [das|den|die|ein|eine|einen|mein|meine|meinen] {object} [haben]"
        - "{object} bitte"
        - "[bitte] bring [das|den|die|ein|eine|einen|mein|meine|meinen] {object} (her|hierher|zu mir)"
        - "kann ich [bitte] [das|den|die|ein|eine|einen|mein|meine|meinen] {object} haben"
        - "ich habe Durst bring mir [ein|eine|einen] {object}"
        - "reich mir [mal] [das|den|die|mein|meine|meinen] {object}"
    next: locate
  - id: locate
    type: compute
    assign:
      - {var: here, value: "default(context('worker_location'), 'living_room')"}
    next: fetch
  - id: fetch
    type: call
    task: move_object
    args: {object: object, destination: here}
    on_exception: failed
    exception_var: problem
    next: arrived
  - id: failed
    type: say
    text: {en: "I could not bring {object}: {problem}", de: "Ich konnte {object} nicht bringen: {problem}"}
    next: done
  - id: arrived
    type: say
    text: {en: "Here is {object}.", de: "Hier ist {object}."}
    next: done
  - {id: done, type: end}
