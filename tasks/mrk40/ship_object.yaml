id: ship_object
description: >
  Ship a finished wristwatch (thesis Fig. 88): a gold finish is inspected for scratches first;
  on a defect the worker is told; otherwise the watch goes to the shipping table.
callable: true
nodes:
  - id: start
    type: entry
    parameters:
      - name: object
        type: instance
        concepts: [ObjectEntity, FinishedWristwatch]
        ask: {en: "Which watch should I ship?", de: "Welche Uhr soll ich versenden?"}
    templates:
      en:
        - "ship {object}"
        - "[please] (ship|send) [the] {object} [to the customer] [please]"
        - "send the {object} to the customer"
        - "(can|could) you (ship|send) [the] {object} [to the customer]"
        - "[please] bring the {object} to the (shipment desk|shipping table|shipping)"
        - "you can send the {object} now"
        - "the {object} is (done|finished|ready) [so ship it]"
        - "I need [the] {object} shipped"
        - "(deliver|dispatch) [the] {object}"
        - "would you please send [the] {object} off"
        - "{object} to (shipping|the customer)"
        - "(ship|send|dispatch) [the] {object} (out|off) [to the client|to the customer]"
        - "the {object} is ready to go out"
        - "(mail|post) [the] {object} to the (customer|client)"
        - "get [the] {object} out to the (customer|client)"
        - "[please] hand [the] {object} over to shipping"
      de:
        - "versende {object}"
        - "[bitte] (versende|verschicke|schicke) [das|den|die] {object} [an den Kunden] [bitte]"
        - "(kannst|könntest) du [das|den|die] {object} (versenden|verschicken)"
        - "bring [das|den|die] {object} zum Versand"
        - "[das|der|die] {object} ist fertig"
        - "du kannst [das|den|die] {object} jetzt versenden"
        - "ich möchte [das|den|die] {object} versenden"
        - "schick [das|den|die] {object} an den Kunden"
        - "würdest du bitte [das|den|die] {object} verschicken"
        - "{object} (zum Versand|an den Kunden)"
        - "(verschick|versende|schick) [bitte] [das|den|die] {object} [an den Kunden|zum Kunden]"
        - "[das|der|die] {object} kann (raus|weg|zum Versand)"
        - "[das|der|die] {object} geht an den Kunden"
        - "liefere [das|den|die] {object} an den Kunden aus"
    next: gold
  - id: gold
    type: if
    condition: "isa(object, 'GoldFinish')"
    then: inspect
    else: ship
  - id: inspect
    type: call
    task: inspect_object
    args: {object: object, aspect: "'scratches'"}
    on_exception: tell
    exception_var: problem
    next: ship
  - id: tell
    type: say
    text:
      en: "I did not ship {object}: {problem}"
      de: "Ich habe {object} nicht versendet: {problem}"
    next: not_shipped
  - {id: not_shipped, type: end}
  - {id: ship, type: call, task: move_object, args: {object: object, destination: "'shipping'"}, next: shipped}
  - id: shipped
    type: say
    text: {en: "{object} is at the shipping table.", de: "{object} ist am Versandtisch."}
    next: done
  - {id: done, type: end}
