# Confidence bands (thesis §5.2.3) and planner refusals with correction.
world: mrk40
lang: en
steps:
  # 0.5–0.8: say what was understood, wait for yes/no; "no" → say it differently.
  - user: "Bring me the EdelGold B-"
    parse: {intent: bring_object, confidence: 0.65, entities: [{slot: object, value: edelgold_b_minus, text: "EdelGold B-"}]}
    expect: [{say: confirm, contains: ["You want me to bring the EdelGold B- to you?"]}]
    expectation: yes_no
  - user: "no"
    parse: {intent: deny, confidence: 0.97}
    expect: [{say: rephrase, contains: ["in other words"]}]
    expectation: request
  # Not an answer: ask for yes or no again.
  - user: "Bring me the EdelGold B-"
    parse: {intent: bring_object, confidence: 0.7, entities: [{slot: object, value: edelgold_b_minus, text: "EdelGold B-"}]}
    expect: [{say: confirm}]
  - user: "hmm"
    parse: {intent: none, confidence: 0.3}
    expect: [{say: confirm, contains: ["Please answer yes or no.", "You want me to bring the EdelGold B- to you?"]}]
    expectation: yes_no
  - user: "yes"
    parse: {intent: affirm, confidence: 0.95}
    expect: [{plan: "bring_object(object=edelgold_b_minus)"}]
  # A refusal naming the parameter: explained, then the parameter is asked again.
  - refused:
      cause: not_at_location
      message: "The EdelGold B- is not in the storage, it is at the workbench."
      parameter: object
    expect:
      - {say: failure, contains: ["The EdelGold B- is not in the storage, it is at the workbench."]}
      - {say: question, awaiting: object, contains: ["Let's correct that."], asks: [bring_object, object]}
  - user: "the Precise Clock A3 then"
    parse: {intent: bring_object, confidence: 0.6, entities: [{slot: object, value: precise_clock_a3, text: "Precise Clock A3"}]}
    expect: [{plan: "bring_object(object=precise_clock_a3)"}]
  # A refusal naming no parameter: explained, the request is over.
  - refused: {cause: no_robot, message: "No robot can reach the storage right now."}
    expect: [{say: failure, contains: ["No robot can reach the storage right now."]}]
    expectation: request
  # Below 0.5, or `none`: say it differently.
  - user: "Bring me the thing"
    parse: {intent: bring_object, confidence: 0.42}
    expect: [{say: rephrase, contains: ["say it differently"]}]
  - user: "What time is it?"
    parse: {intent: none, confidence: 0.99}
    expect: [{say: rephrase}]
  # A sure NLU with an unsure speech recognizer is unsure.
  - user: "Bring me the EdelGold B-"
    asr: 0.4
    parse: {intent: bring_object, confidence: 0.95, entities: [{slot: object, value: edelgold_b_minus, text: "EdelGold B-"}]}
    expect: [{say: rephrase}]
  - user: "Bring me the EdelGold B-"
    asr: 0.8
    parse: {intent: bring_object, confidence: 0.95, entities: [{slot: object, value: edelgold_b_minus, text: "EdelGold B-"}]}
    expect: [{say: confirm}]
  # A new sure request while confirming replaces the old one.
  - user: "Inspect the Precise Clock A3 for scratches"
    parse: {intent: inspect_object, confidence: 0.93, entities: [{slot: object, value: precise_clock_a3, text: "Precise Clock A3"}, {slot: aspect, value: scratches, text: scratches}]}
    expect: [{plan: "inspect_object(object=precise_clock_a3, aspect=scratches)"}]
  - planned: [{robot: kuka_1, skill: inspect, location: kuka_cell, inputs: {object: precise_clock_a3}}]
    expect: [{say: announce}, {submit: true}]
  - submit_failed: "the executor is full"
    expect: [{say: failure, contains: ["I could not start that: the executor is full"]}]
  # "yes" with nothing to confirm; an optional parameter takes its default silently.
  - user: "yes"
    parse: {intent: affirm, confidence: 0.9}
    expect: [{say: info, contains: ["nothing to confirm"]}]
  - user: "can you inspect it"
    parse: {intent: inspect_object, confidence: 0.9, entities: [{slot: object, value: "@it", text: it}]}
    expect: [{plan: "inspect_object(object=precise_clock_a3, aspect=scratches)"}]
