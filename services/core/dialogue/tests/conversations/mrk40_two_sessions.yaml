# Two workers at once: each session has its own discourse memory and workpiece, and a job
# event of one session means nothing to the other. Session b speaks German.
world: mrk40
steps:
  - session: a
    user: "Please bring me the EdelGold B-"
    parse: {intent: bring_object, confidence: 0.93, lang: en, entities: [{slot: object, value: edelgold_b_minus, text: "EdelGold B-"}]}
    expect: [{plan: "bring_object(object=edelgold_b_minus)"}]
  - session: b
    user: "Bring mir das Berger Classic Gehäuse"
    parse: {intent: bring_object, confidence: 0.93, lang: de, entities: [{slot: object, value: berger_classic, text: "Berger Classic"}]}
    expect: [{plan: "bring_object(object=berger_classic)"}]
  - session: a
    planned: [{robot: mobipick_1, skill: grab, location: storage, inputs: {object: edelgold_b_minus}}, {robot: mobipick_1, skill: move, location: workbench, inputs: {object: edelgold_b_minus}}]
    expect: [{say: announce, contains: ["MobiPick brings"]}, {submit: true}]
  - session: b
    planned: [{robot: baxter_1, skill: grab, location: storage, inputs: {object: berger_classic}}, {robot: baxter_1, skill: move, location: workbench, inputs: {object: berger_classic}}]
    expect: [{say: announce, contains: ["bringt Berger Classic"]}, {submit: true}]
  - {session: a, submitted: ja}
  - {session: b, submitted: jb}
  # a's job event fed to b: not b's business.
  - session: b
    job: {id: ja, state: succeeded, tagged: a}
    expect: []
  - session: a
    job: {id: ja, state: succeeded}
    expect: [{say: done, contains: ["EdelGold B-"]}]
  - session: b
    job: {id: jb, state: succeeded}
    expect: [{say: done, contains: ["Berger Classic"]}]
  - session: a
    user: "can you inspect it"
    parse: {intent: inspect_object, confidence: 0.9, lang: en, entities: [{slot: object, value: "@it", text: it}]}
    expect: [{plan: "inspect_object(object=edelgold_b_minus, aspect=scratches)"}]
  - session: b
    user: "Kontrollier mal mein aktuelles Werkstück auf Dellen"
    parse: {intent: inspect_object, confidence: 0.9, lang: de, entities: [{slot: object, value: "@workpiece", text: "mein aktuelles Werkstück"}, {slot: aspect, value: dents, text: Dellen}]}
    expect: [{plan: "inspect_object(object=berger_classic, aspect=dents)"}]
  - session: b
    user: "Was machst du?"
    parse: {intent: none, confidence: 0.9, lang: de}
    expect: [{say: info, contains: ["Ich plane gerade deine letzte Anfrage."], not_contains: ["EdelGold"]}]
