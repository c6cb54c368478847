# Thesis §7.5, the worker's session in German (language detected from the first utterance).
# The NLU may name the finished watch by an id the KB does not have (its eval set says
# `custom_watch_1`): the dialogue grounds the words "fertige Uhr" to the finished workpiece.
world: mrk40
worker_location: workbench
steps:
  - user: "Bring mir bitte das EdelGold B- Gehäuse"
    parse: {intent: bring_object, confidence: 0.92, lang: de, entities: [{slot: object, value: edelgold_b_minus, text: "EdelGold B-"}]}
    expect: [{plan: "bring_object(object=edelgold_b_minus)"}]
  - planned:
      - {robot: mobipick_1, skill: grab, location: storage, inputs: {object: edelgold_b_minus}, s: 15}
      - {robot: mobipick_1, skill: move, location: workbench, inputs: {object: edelgold_b_minus}, s: 25}
    expect:
      - {say: announce, contains: ["In Ordnung: MobiPick bringt EdelGold B- zum Ort „Werkbank“", "40 Sekunden"]}
      - {submit: true}
  - submitted: gehaeuse
  - job: {id: gehaeuse, say: "Hier ist EdelGold B-."}
    expect: [{say: progress, contains: ["Hier ist EdelGold B-."]}]
  - job: {id: gehaeuse, state: succeeded}
    expect: [{say: done, contains: ["Erledigt: EdelGold B- zu dir bringen."]}]

  - user: "Ich bräuchte noch ein Precise Clock A3 Uhrwerk"
    parse: {intent: bring_object, confidence: 0.9, lang: de, entities: [{slot: object, value: precise_clock_a3, text: "Precise Clock A3"}]}
    expect: [{plan: "bring_object(object=precise_clock_a3)"}]
  - planned:
      - {robot: mobipick_1, skill: grab, location: storage, inputs: {object: precise_clock_a3}}
      - {robot: mobipick_1, skill: move, location: workbench, inputs: {object: precise_clock_a3}}
    expect: [{say: announce, contains: ["Precise Clock A3"]}, {submit: true}]
  - submitted: uhrwerk
  - job: {id: uhrwerk, state: succeeded}
    expect: [{say: done}]

  - user: "Gib mir die passenden Schrauben"
    parse: {intent: hand_screws, confidence: 0.87, lang: de}
    expect: [{plan: "hand_screws(target=edelgold_b_minus)"}]
  - planned:
      - {robot: mobipick_1, skill: grab, location: storage, inputs: {object: screws_m1_3mm}}
      - {robot: mobipick_1, skill: move, location: workbench, inputs: {object: screws_m1_3mm}}
    expect: [{say: announce, contains: ["MobiPick bringt M1-Schrauben 3 mm zum Ort „Werkbank“"]}, {submit: true}]
  - submitted: schrauben
  - job: {id: schrauben, state: succeeded}
    expect: [{say: done, contains: ["Schrauben"]}]

  - user: "Ich habe das Uhrwerk eingeschraubt"
    parse: {intent: hand_screws, confidence: 0.6, lang: de}
    expect:
      - report: [[precise_clock_a3, joined_to, edelgold_b_minus], [precise_clock_a3, location, edelgold_b_minus], [precise_clock_a3, joined_by, hand]]
      - {say: info, contains: ["Notiert: Precise Clock A3 ist jetzt Teil von EdelGold B-."]}

  - user: "Kleb das Crystalclear 45mm Deckglas auf mein aktuelles Werkstück"
    parse:
      intent: glue_parts
      confidence: 0.9
      lang: de
      entities:
        - {slot: part, value: crystalclear_45mm, text: "Crystalclear 45mm"}
        - {slot: target, value: "@workpiece", text: "mein aktuelles Werkstück"}
    expect: [{plan: "glue_parts(part=crystalclear_45mm, target=edelgold_b_minus)"}]
  - planned:
      - {robot: mobipick_1, skill: grab, location: storage, inputs: {object: crystalclear_45mm}}
      - {robot: mobipick_1, skill: move, location: yumi_cell, inputs: {object: crystalclear_45mm}}
      - {robot: yumi_1, skill: glue, location: yumi_cell, inputs: {part: crystalclear_45mm, target: edelgold_b_minus}, s: 60}
    expect:
      - {say: announce, contains: ["YuMi klebt Crystalclear 45mm am Ort „YuMi-Zelle“"]}
      - {submit: true}
  - submitted: kleben
  - job: {id: kleben, running: [yumi_1, glue]}
  - user: "Was machst du gerade?"
    parse: {intent: none, confidence: 0.8, lang: de}
    expect: [{say: info, contains: ["Gerade: Crystalclear 45mm auf EdelGold B- kleben (gerade YuMi: klebt)"]}]
  - kb_set: [[crystalclear_45mm, joined_to, edelgold_b_minus]]
    job: {id: kleben, state: succeeded}
    expect: [{say: done, contains: ["Erledigt: Crystalclear 45mm auf EdelGold B- kleben."]}]

  - user: "Hol mir mal das braune Lederarmband"
    parse: {intent: bring_object, confidence: 0.9, lang: de, entities: [{slot: object, value: brown_leather_band, text: "braune Lederarmband"}]}
    expect: [{plan: "bring_object(object=brown_leather_band)"}]
  - planned:
      - {robot: mobipick_1, skill: grab, location: storage, inputs: {object: brown_leather_band}}
      - {robot: mobipick_1, skill: move, location: workbench, inputs: {object: brown_leather_band}}
    expect: [{say: announce, contains: ["braunes Lederarmband"]}, {submit: true}]
  - submitted: armband
  - job: {id: armband, state: succeeded}
    expect: [{say: done}]

  - user: "Fertig, das Armband ist dran"
    parse: {intent: none, confidence: 0.3, lang: de}
    expect:
      - report:
          - [brown_leather_band, joined_to, edelgold_b_minus]
          - [brown_leather_band, location, edelgold_b_minus]
          - [brown_leather_band, joined_by, hand]
          - [edelgold_b_minus, +FinishedWristwatch, null]
      - {say: info, contains: ["braunes Lederarmband ist jetzt Teil von EdelGold B-", "EdelGold B- ist jetzt fertig (fertige Uhr)"]}

  - user: "Verschick die fertige Uhr an den Kunden"
    parse: {intent: ship_object, confidence: 0.88, lang: de, entities: [{slot: object, value: custom_watch_1, text: "fertige Uhr"}]}
    expect: [{plan: "ship_object(object=edelgold_b_minus)"}]
  - planned:
      - {robot: mobipick_1, skill: grab, location: workbench, inputs: {object: edelgold_b_minus}}
      - {robot: mobipick_1, skill: move, location: yumi_cell, inputs: {object: edelgold_b_minus}}
      - {robot: yumi_1, skill: inspect, location: yumi_cell, inputs: {object: edelgold_b_minus}}
      - {robot: mobipick_1, skill: grab, location: yumi_cell, inputs: {object: edelgold_b_minus}}
      - {robot: mobipick_1, skill: move, location: shipping, inputs: {object: edelgold_b_minus}}
    expect:
      - {say: announce, contains: ["YuMi prüft EdelGold B- am Ort „YuMi-Zelle“", "zum Ort „Versandtisch“"]}
      - {submit: true}
  - submitted: versand
  - job: {id: versand, state: succeeded}
    expect: [{say: done, contains: ["Erledigt: EdelGold B- an den Kunden versenden."]}]
