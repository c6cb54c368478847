id: bring_object
description: Bring a ball or cube from the warehouse to the workbench.
callable: true
nodes:
  - id: start
    type: entry
    parameters:
      - name: object
        type: instance
        concepts: [GraspableEntity]
        ask: {en: "What should I bring you, a ball or a cube?", de: "Was soll ich dir bringen, eine Kugel oder einen Würfel?"}
    templates:
      en:
        - "bring me {object}"
        - "[please] bring me [the|a|an] {object} [please]"
        - "I need [the|a|an] {object}"
        - "(can|could) you (bring|get|fetch) me [the|a|an] {object}"
        - "(hand|give|pass) me [the|a|an] {object}"
        - "(get|fetch) [me] [the|a|an] {object}"
        - "{object} please"
        - "I (want|would like) [the|a|an] {object}"
        - "put [the|a|an] {object} on the workbench"
        - "would you please bring [the|a|an] {object} to the workbench"
        - "(deliver|bring) [another|one more|a new] {object} to (me|my place|the workbench|my bench)"
        - "(give|get) me (another|one more) {object}"
        - "I'd like [to have] (a|an|another) {object} [here]"
        - "could I (get|have) [a|an|another] {object} [from the warehouse]"
        - "(fetch|grab|get) [me] a new {object} [for me] [please]"
        - "[a|an|another] {object} please"
        - "I could use [a|an|another] {object}"
      de:
        - "bring mir {object}"
        - "[bitte] bring mir [das|den|die|ein|eine|einen] {object} [bitte]"
        - "ich brauche [das|den|die|ein|eine|einen] {object}"
        - "(kannst|könntest) du mir [das|den|die|ein|eine|einen] {object} bringen"
        - "gib mir [das|den|die|ein|eine|einen] {object}"
        - "hol [mir] [das|den|die|ein|eine|einen] {object}"
        - "{object} bitte"
        - "ich hätte gern [das|den|die|ein|eine|einen] {object}"
        - "leg [das|den|die|ein|eine|einen] {object} auf die Werkbank"
        - "würdest du mir bitte [das|den|die|ein|eine|einen] {object} bringen"
        - "noch (ein|eine|einen) {object} [bitte]"
        - "(kannst|könntest) du mir (ein|eine|einen) {object} (aus dem Lager|vom Lager) holen"
        - "(liefer|liefere) mir [bitte] (ein|eine|einen) [neue|neuen|neues] {object}"
        - "ich hätte gerne [noch] (ein|eine|einen) {object}"
        - "ich (bräuchte|benötige) [noch] (ein|eine|einen) {object}"
        - "besorg mir [bitte] (ein|eine|einen) {object}"
    next: fetch
  - {id: fetch, type: call, task: move_object, args: {object: object, destination: "'workbench'"}, next: done}
  - {id: done, type: end}
