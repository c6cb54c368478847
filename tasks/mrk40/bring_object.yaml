id: bring_object
description: >
  Bring an object to the worker's place (thesis Fig. 89); a few nodes catch an empty stock.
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
        - "[please] bring me [the|a|an|some] {object} [please]"
        - "I need [the|a|an|some] {object}"
        - "(can|could) you (bring|get|fetch) me [the|a|an|some] {object}"
        - "(hand|pass|give) me [the|a|an|some] {object}"
        - "(get|fetch) [me] [the|a|an|some] {object}"
        - "supply me with [a set of] [the|a|an|some] {object}"
        - "{object} please"
        - "I (want|would like) [the|a|an|some] {object}"
        - "would you please bring [the|a|an|some] {object} to my (workbench|place)"
        - "deliver [the|a|an|some] {object} to me"
        - "could I (have|get) [the|a|an|some] {object} [over here|here] [please]"
        - "(fetch|grab|get) [the|a|an|some] {object} for me [please]"
        - "(deliver|bring) [the|a|an|some] {object} to (me|my place|my workbench|here)"
        - "I'm (missing|out of) [the|a|an] {object}"
        - "(go and|please) (get|fetch) [the|a|an] {object} from (storage|the warehouse|the shelf)"
        - "[the|a|an] {object} would be (great|nice|helpful)"
        - "I'd like to have [the|a|an] {object} [here]"
        - "I could use [the|a|an|some] {object}"
        - "[please] provide me with [the|a|an|some] {object}"
        - "do you have [the|a|an] {object} for me"
        - "I need the {object} [please|now|here]"
        - "I (still|also|really) need [the|a|an|some] {object}"
      de:
        - "bring mir {object}"
        - "[bitte] bring mir [das|den|die|ein|eine|einen] {object} [bitte]"
        - "ich brauche [das|den|die|ein|eine|einen] {object}"
        - "(kannst|könntest) du mir [das|den|die|ein|eine|einen] {object} bringen"
        - "gib mir [das|den|die|ein|eine|einen] {object}"
        - "hol [mir] [das|den|die|ein|eine|einen] {object}"
        - "ich hätte gern [das|den|die|ein|eine|einen] {object}"
        - "{object} bitte"
        - "reich mir [das|den|die|ein|eine|einen] {object}"
        - "würdest du mir bitte [das|den|die|ein|eine|einen] {object} an die Werkbank bringen"
        - "kann ich [das|den|die|ein|eine|einen] {object} haben"
        - "(liefer|liefere) mir [bitte] [das|den|die|ein|eine|einen] {object}"
        - "(kannst|könntest) du mir [das|den|die|ein|eine|einen] {object} (liefern|holen|geben|reichen)"
        - "ich (bräuchte|benötige) [noch] [das|den|die|ein|eine|einen] {object}"
        - "mir fehlt [noch] [das|der|die|ein|eine] {object}"
        - "hol mir [mal] [das|den|die|ein|eine|einen] {object} [aus dem Lager]"
        - "[das|den|die|ein|eine|einen] {object} (hierher|zu mir) [bitte]"
        - "gib mir [mal] [das|den|die|ein|eine|einen] {object} her"
        - "ich möchte [das|den|die|ein|eine|einen] {object} haben"
        - "besorg mir [bitte] [das|den|die|ein|eine|einen] {object}"
        - "ich brauche (noch|jetzt|auch) [das|den|die|ein|eine|einen] {object}"
    next: locate
  - id: locate
    type: compute
    assign:
      - {var: here, value: "default(context('worker_location'), 'workbench')"}
      - {var: A, value: "location_of(object)"}
    next: in_stock
  - id: in_stock
    type: if
    condition: "A != null"
    then: fetch
    else: empty
  - id: empty
    type: say
    text: {en: "Sorry, {object} is out of stock.", de: "Leider ist {object} nicht mehr auf Lager."}
    next: nothing
  - {id: nothing, type: end}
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
    next: nothing
  - id: arrived
    type: say
    text: {en: "Here is {object}.", de: "Hier ist {object}."}
    next: done
  - {id: done, type: end}
