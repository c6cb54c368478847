# Cancel at every stage (thesis §5.2.6): while confirming, while asking, while planning, while
# the submission is in flight, while the job runs; and with nothing to cancel.
world: mrk40
lang: en
steps:
  - user: "Bring me the EdelGold B-"
    parse: {intent: bring_object, confidence: 0.7, entities: [{slot: object, value: edelgold_b_minus, text: "EdelGold B-"}]}
    expect: [{say: confirm}]
  - user: "cancel"
    parse: {intent: affirm, confidence: 0.3}
    expect: [{say: info, contains: ["cancelled that request"]}]
    expectation: request

  - user: "Move the EdelGold B- housing"
    parse: {intent: move_object, confidence: 0.9, entities: [{slot: object, value: edelgold_b_minus, text: "EdelGold B-"}]}
    expect: [{say: question, awaiting: destination, asks: [move_object, destination]}]
  - user: "Forget it"
    parse: {intent: cancel, confidence: 0.9}
    expect: [{say: info, contains: ["cancelled that request"]}]
    expectation: request

  - user: "Move the EdelGold B- to the Kuka cell"
    parse: {intent: move_object, confidence: 0.9, entities: [{slot: object, value: edelgold_b_minus, text: "EdelGold B-"}, {slot: destination, value: kuka_cell, text: "Kuka cell"}]}
    expect: [{plan: "move_object(object=edelgold_b_minus, destination=kuka_cell)"}]
  - user: "stop"
    parse: {intent: cancel, confidence: 0.95}
    expect: [{say: info, contains: ["cancelled that request"]}]
  # The plan that comes in late is dropped.
  - planned: [{robot: mobipick_1, skill: grab, location: storage, inputs: {object: edelgold_b_minus}}]
    expect: []
  - user: "status"
    parse: {intent: none, confidence: 0.5}
    expect: [{say: info, contains: ["Nothing is running for you right now."]}]

  # Cancelled while the submission is in flight: cancelled as soon as the job id is known.
  - user: "Bring me the EdelGold B-"
    parse: {intent: bring_object, confidence: 0.9, entities: [{slot: object, value: edelgold_b_minus, text: "EdelGold B-"}]}
    expect: [{plan: "bring_object(object=edelgold_b_minus)"}]
  - planned: [{robot: mobipick_1, skill: grab, location: storage, inputs: {object: edelgold_b_minus}}, {robot: mobipick_1, skill: move, location: workbench, inputs: {object: edelgold_b_minus}}]
    expect: [{say: announce}, {submit: true}]
  - user: "cancel that"
    parse: {intent: cancel, confidence: 0.9}
    expect: [{say: info, contains: ["I am cancelling: bring the EdelGold B- to you."]}]
  - submitted: j1
    expect: [{cancel: j1}, {say: info, contains: ["cancelling"]}]
  - job: {id: j1, state: cancelled}
    expect: [{say: info, contains: ["Cancelled: bring the EdelGold B- to you."]}]

  # Cancelled while the job runs.
  - user: "I need a Precise Clock A3"
    parse: {intent: bring_object, confidence: 0.9, entities: [{slot: object, value: precise_clock_a3, text: "Precise Clock A3"}]}
    expect: [{plan: "bring_object(object=precise_clock_a3)"}]
  - planned: [{robot: mobipick_1, skill: grab, location: storage, inputs: {object: precise_clock_a3}}, {robot: mobipick_1, skill: move, location: workbench, inputs: {object: precise_clock_a3}}]
    expect: [{say: announce}, {submit: true}]
  - submitted: j2
  - job: {id: j2, state: running}
  - job: {id: j2, running: [mobipick_1, move]}
  - user: "what is going on"
    parse: {intent: none, confidence: 0.6}
    expect: [{say: info, contains: ["Right now: bring the Precise Clock A3 to you (now MobiPick moves)."]}]
  - user: "abort"
    parse: {intent: cancel, confidence: 0.9}
    expect: [{cancel: j2}, {say: info, contains: ["I am cancelling: bring the Precise Clock A3 to you."]}]
  - job: {id: j2, state: cancelled}
    expect: [{say: info, contains: ["Cancelled"]}]
  # A repeated event is ignored.
  - job: {id: j2, state: cancelled}
    expect: []
  - user: "cancel"
    parse: {intent: cancel, confidence: 0.9}
    expect: [{say: info, contains: ["There is nothing to cancel."]}]
