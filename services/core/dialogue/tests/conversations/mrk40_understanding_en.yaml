# What the dialogue does with requests it must not guess at: unknown names, commands no task
# offers, questions, kinds with several different models, a new request while a question is
# open, a follow-up that names only the new thing, thanks.
world: mrk40
lang: en
worker_location: workbench
steps:
  # An unknown name is said back, never swapped for a known one.
  - user: "Bring me the ceramic housing"
    parse: {intent: bring_object, confidence: 0.9, unknown: {object: "ceramic housing"}}
    expect: [{say: failure, contains: ["\"ceramic housing\"", "nothing by that name"]}]
    expectation: request
  # A command about a known thing that no task does: refused with what is possible.
  - user: "Sand the EdelGold B-"
    parse: {intent: none, confidence: 0.9, entities: [{value: edelgold_b_minus, text: "EdelGold B-"}]}
    expect: [{say: failure, contains: ["cannot do that with the EdelGold B-", "bring object"]}]
  # A confident out-of-scope command: refused too; small talk is not (see confirm_refuse).
  - user: "Spin around"
    parse: {intent: none, confidence: 0.9}
    expect: [{say: failure, contains: ["I cannot do that"]}]
  # Questions are answered from the KB, whatever the NLU made of them.
  - user: "Where is the steel band?"
    parse: {intent: bring_object, confidence: 0.6, entities: [{slot: object, value: steel_band, text: "steel band"}]}
    expect: [{say: info, contains: ["steel band is at the storage"]}]
    expectation: request
  - user: "What can you do?"
    parse: {intent: none, confidence: 0.8}
    expect: [{say: info, contains: ["bring object", "move object"]}]
  # "A housing" fits three different models: ask which one.
  - user: "Bring me a housing"
    parse: {intent: bring_object, confidence: 0.95, entities: [{slot: object, value: housing, text: housing}]}
    expect: [{say: question, awaiting: object, contains: ["several kinds of \"housing\""]}]
  # A confident request for another task while the question is open: the new request wins.
  - user: "Move the steel band to the Kuka cell"
    parse: {intent: move_object, confidence: 0.95, entities: [{slot: object, value: steel_band, text: "steel band"}, {slot: destination, value: kuka_cell, text: "Kuka cell"}]}
    expect: [{plan: "move_object(object=steel_band, destination=kuka_cell)"}]
  - planned:
      - {robot: mobipick_1, skill: grab, location: storage, inputs: {object: steel_band}}
      - {robot: mobipick_1, skill: move, location: kuka_cell, inputs: {object: steel_band}}
    expect: [{say: announce}, {submit: true}]
  - submitted: move_band
  - job: {id: move_band, state: succeeded}
    expect: [{say: done}]
  # "And the Precise Clock A3": the last task again with the new thing.
  - user: "and the Precise Clock A3"
    parse: {intent: bring_object, confidence: 0.55, entities: [{slot: object, value: precise_clock_a3, text: "Precise Clock A3"}]}
    expect: [{plan: "move_object(object=precise_clock_a3, destination=kuka_cell)"}]
  - planned:
      - {robot: mobipick_1, skill: grab, location: storage, inputs: {object: precise_clock_a3}}
      - {robot: mobipick_1, skill: move, location: kuka_cell, inputs: {object: precise_clock_a3}}
    expect: [{say: announce}, {submit: true}]
  - submitted: move_clock
  # "No, the B2": the job just started is the wrong one: stopped, and the corrected one asked for.
  - user: "no, the Precise Clock B2"
    parse: {intent: deny, confidence: 0.6, entities: [{slot: object, value: precise_clock_b2, text: "Precise Clock B2"}]}
    expect: [{say: info, contains: ["I am stopping: move the Precise Clock A3"]}, {cancel: move_clock}, {plan: "move_object(object=precise_clock_b2, destination=kuka_cell)"}]
  - job: {id: move_clock, state: cancelled}
    expect: [{say: info}]
  - user: "thanks!"
    parse: {intent: affirm, confidence: 0.7}
    expect: [{say: info, contains: ["welcome"]}]
    expectation: request
