id: ship_workpiece
description: Send the finished workpiece to the customer.
callable: true
nodes:
  - id: start
    type: entry
    parameters: []
    templates:
      en:
        - "ship the workpiece"
        - "[please] (ship|send) [the|my] (workpiece|piece|object) [to the customer] [please]"
        - "(can|could) you (ship|send) [it|the workpiece]"
        - "I am (done|finished)"
        - "the workpiece is (done|finished|ready)"
        - "send it (off|away|to the customer)"
        - "ship it"
        - "(mail|post) [the] workpiece"
        - "deliver the workpiece to the customer"
        - "would you please send the workpiece to the customer"
        - "(send|ship|post|mail) (my|the) finished (piece|workpiece|product) [off] [to the client|to the customer]"
        - "the (product|workpiece|piece) is (complete|done) [so] (send|ship) it [off]"
        - "I'm (done|finished) [so] (ship|send) it [off]"
        - "(dispatch|deliver) my (piece|workpiece)"
      de:
        - "versende das Werkstück"
        - "[bitte] (versende|verschicke|schicke) [das|mein] Werkstück [an den Kunden] [bitte]"
        - "(kannst|könntest) du [es|das Werkstück] (versenden|verschicken)"
        - "ich bin fertig"
        - "das Werkstück ist fertig"
        - "schick es (weg|ab|an den Kunden)"
        - "versende es"
        - "[das] Werkstück per Post (verschicken|versenden)"
        - "liefere das Werkstück an den Kunden"
        - "würdest du bitte das Werkstück an den Kunden schicken"
        - "[das] fertige Werkstück (kann|soll) (zur Post|zum Kunden|raus)"
        - "ich bin fertig [also] (schick|versende) es [ab|weg]"
        - "(verschick|versende) mein Werkstück [bitte]"
        - "mein Werkstück ist (fertig|komplett)"
    next: find
  - id: find
    type: compute
    assign:
      - {var: workpiece, value: "first(instances_of('Workpiece'))"}
    next: has
  - {id: has, type: if, condition: "workpiece != null", then: ship, else: none}
  - id: none
    type: say
    text: {en: "There is no workpiece to ship.", de: "Es gibt kein Werkstück zum Versenden."}
    next: done
  - {id: ship, type: call, task: move_object, args: {object: workpiece, destination: "'shipping'"}, next: tell}
  - id: tell
    type: say
    text: {en: "The workpiece is on its way to the customer.", de: "Das Werkstück ist auf dem Weg zum Kunden."}
    next: done
  - {id: done, type: end}
