# Thesis §7.5, the worker's session (English): EdelGold B- housing, Precise Clock A3 screwed by
# hand, Crystalclear 45mm glued by YuMi, brown leather band attached by hand, shipped with
# inspection. The language is detected from the first utterance.
world: mrk40
worker_location: workbench
steps:
  # 1. "Please bring me the EdelGold B-"
  - user: "Please bring me the EdelGold B-"
    parse: {intent: bring_object, confidence: 0.93, lang: en, entities: [{slot: object, value: edelgold_b_minus, text: "EdelGold B-"}]}
    expect:
      - plan: "bring_object(object=edelgold_b_minus)"
    expectation: request
  - planned:
      - {robot: mobipick_1, skill: grab, location: storage, inputs: {object: edelgold_b_minus}, s: 15}
      - {robot: mobipick_1, skill: move, location: workbench, inputs: {object: edelgold_b_minus}, s: 25}
    expect:
      - {say: announce, contains: ["MobiPick brings the EdelGold B- to the workbench", "40 seconds"]}
      - {submit: true}
  - submitted: bring_housing
  - job: {id: bring_housing, say: "Here is EdelGold B-."}
    expect: [{say: progress, contains: ["Here is EdelGold B-."]}]
  - job: {id: bring_housing, state: succeeded}
    expect: [{say: done, contains: ["bring the EdelGold B- to you"]}]

  # 2. "I need a Precise Clock A3"
  - user: "I need a Precise Clock A3"
    parse: {intent: bring_object, confidence: 0.9, entities: [{slot: object, value: precise_clock_a3, text: "Precise Clock A3"}]}
    expect: [{plan: "bring_object(object=precise_clock_a3)"}]
  - planned:
      - {robot: mobipick_1, skill: grab, location: storage, inputs: {object: precise_clock_a3}}
      - {robot: mobipick_1, skill: move, location: workbench, inputs: {object: precise_clock_a3}}
    expect:
      - {say: announce, contains: ["MobiPick brings the Precise Clock A3 to the workbench"]}
      - {submit: true}
  - submitted: bring_clockwork
  - job: {id: bring_clockwork, state: succeeded}
    expect: [{say: done, contains: ["Precise Clock A3"]}]

  # 3. "Hand me the appropriate screws": the workpiece (first housing delivered) is the target.
  - user: "Hand me the appropriate screws"
    parse: {intent: hand_screws, confidence: 0.88}
    expect: [{plan: "hand_screws(target=edelgold_b_minus)"}]
  - planned:
      - {robot: mobipick_1, skill: grab, location: storage, inputs: {object: screws_m1_3mm}}
      - {robot: mobipick_1, skill: move, location: workbench, inputs: {object: screws_m1_3mm}}
    expect:
      - {say: announce, contains: ["MobiPick brings the M1 screws 3 mm to the workbench"]}
      - {submit: true}
  - submitted: screws
  - job: {id: screws, state: succeeded}
    expect: [{say: done, contains: ["screws", "EdelGold B-"]}]

  # 4. The worker screws the clockwork in by hand and says so.
  - user: "I have screwed the clockwork in"
    parse: {intent: hand_screws, confidence: 0.55}
    expect:
      - report: [[precise_clock_a3, joined_to, edelgold_b_minus], [precise_clock_a3, location, edelgold_b_minus], [precise_clock_a3, joined_by, hand]]
      - {say: info, contains: ["Precise Clock A3 is now part of the EdelGold B-"]}

  # 5. "Glue a Crystalclear 45mm cover glass to my current workpiece."
  - user: "Glue a Crystalclear 45mm cover glass to my current workpiece."
    parse:
      intent: glue_parts
      confidence: 0.91
      entities:
        - {slot: part, value: crystalclear_45mm, text: "Crystalclear 45mm"}
        - {slot: target, value: "@workpiece", text: "my current workpiece"}
    expect: [{plan: "glue_parts(part=crystalclear_45mm, target=edelgold_b_minus)"}]
  - planned:
      - {robot: mobipick_1, skill: grab, location: storage, inputs: {object: crystalclear_45mm}}
      - {robot: mobipick_1, skill: move, location: yumi_cell, inputs: {object: crystalclear_45mm}}
      - {robot: mobipick_1, skill: grab, location: workbench, inputs: {object: edelgold_b_minus}}
      - {robot: mobipick_1, skill: move, location: yumi_cell, inputs: {object: edelgold_b_minus}}
      - {robot: yumi_1, skill: glue, location: yumi_cell, inputs: {part: crystalclear_45mm, target: edelgold_b_minus}, s: 60}
      - {robot: mobipick_1, skill: grab, location: yumi_cell, inputs: {object: edelgold_b_minus}}
      - {robot: mobipick_1, skill: move, location: workbench, inputs: {object: edelgold_b_minus}}
    expect:
      - say: announce
        contains:
          - "MobiPick brings the Crystalclear 45mm to the YuMi cell"
          - "MobiPick brings the EdelGold B- to the YuMi cell"
          - "YuMi glues the Crystalclear 45mm at the YuMi cell"
          - "and MobiPick brings the EdelGold B- to the workbench"
          - "2 minutes"
      - {submit: true}
  - submitted: glue
  - job: {id: glue, running: [yumi_1, glue]}
  # The worker asks what is going on.
  - user: "What are you doing?"
    parse: {intent: none, confidence: 0.7}
    expect: [{say: info, contains: ["glue the Crystalclear 45mm to the EdelGold B-", "now YuMi glues"]}]
  - kb_set: [[crystalclear_45mm, joined_to, edelgold_b_minus], [crystalclear_45mm, location, edelgold_b_minus]]
    job: {id: glue, state: succeeded}
    expect: [{say: done, contains: ["glue the Crystalclear 45mm to the EdelGold B-"]}]

  # 6. "Supply me with a set of brown leather band."
  - user: "Supply me with a set of brown leather band."
    parse: {intent: bring_object, confidence: 0.86, entities: [{slot: object, value: brown_leather_band, text: "brown leather band"}]}
    expect: [{plan: "bring_object(object=brown_leather_band)"}]
  - planned:
      - {robot: mobipick_1, skill: grab, location: storage, inputs: {object: brown_leather_band}}
      - {robot: mobipick_1, skill: move, location: workbench, inputs: {object: brown_leather_band}}
    expect:
      - {say: announce, contains: ["MobiPick brings the brown leather band to the workbench"]}
      - {submit: true}
  - submitted: band
  - job: {id: band, state: succeeded}
    expect: [{say: done}]

  # 7. The worker attaches the band: the watch is complete.
  - user: "Done, the band is on"
    parse: {intent: none, confidence: 0.4}
    expect:
      - report:
          - [brown_leather_band, joined_to, edelgold_b_minus]
          - [brown_leather_band, location, edelgold_b_minus]
          - [brown_leather_band, joined_by, hand]
          - [edelgold_b_minus, +FinishedWristwatch, null]
      - {say: info, contains: ["brown leather band is now part of the EdelGold B-", "now a finished watch"]}

  # 8. "Send the finished watch to the customer." — the finished watch is the workpiece.
  - user: "Send the finished watch to the customer."
    parse: {intent: ship_object, confidence: 0.9}
    expect: [{plan: "ship_object(object=edelgold_b_minus)"}]
  - planned:
      - {robot: mobipick_1, skill: grab, location: workbench, inputs: {object: edelgold_b_minus}}
      - {robot: mobipick_1, skill: move, location: kuka_cell, inputs: {object: edelgold_b_minus}}
      - {robot: kuka_1, skill: inspect, location: kuka_cell, inputs: {object: edelgold_b_minus}}
      - {robot: mobipick_1, skill: grab, location: kuka_cell, inputs: {object: edelgold_b_minus}}
      - {robot: mobipick_1, skill: move, location: shipping, inputs: {object: edelgold_b_minus}}
    expect:
      - {say: announce, contains: ["Kuka inspects the EdelGold B- at the Kuka cell", "to the shipping table"]}
      - {submit: true}
  - submitted: ship
  - job: {id: ship, say: "EdelGold B- is at the shipping table."}
    expect: [{say: progress}]
  - job: {id: ship, state: succeeded}
    expect: [{say: done, contains: ["ship the EdelGold B- to the customer"]}]
  # After shipping there is no current workpiece any more.
  - user: "Check my current workpiece for dents"
    parse: {intent: inspect_object, confidence: 0.9, entities: [{slot: object, value: "@workpiece", text: "my current workpiece"}, {slot: aspect, value: dents}]}
    expect: [{say: question, awaiting: object, contains: ["no current workpiece"]}]
    expectation: "parameter:object"
