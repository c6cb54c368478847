# Values are checked against the KB (thesis §5.2.3): concept constraints, unknown names,
# references with nothing to refer to. An extra task with a `Housing` parameter and no
# questions of its own (generated questions).
world: mrk40
lang: en
extra_tasks:
  - id: engrave_housing
    callable: true
    nodes:
      - id: start
        type: entry
        parameters:
          - {name: housing, type: instance, concepts: [Housing]}
          - {name: text, type: text, required: false, default: "skillmesh"}
      - {id: done, type: end}
steps:
  - user: "Engrave the Crystalclear 45mm"
    parse: {intent: engrave_housing, confidence: 0.9, entities: [{slot: housing, value: crystalclear_45mm, text: "Crystalclear 45mm"}]}
    expect: [{say: question, awaiting: housing, contains: ["The Crystalclear 45mm is not a housing. Which housing (housing)?"]}]
  - user: "the GoldStar X9"
    parse: {intent: bring_object, confidence: 0.6, entities: [{slot: object, value: goldstar_x9, text: "GoldStar X9"}]}
    expect: [{say: question, awaiting: housing, contains: ["I don't know \"GoldStar X9\"."]}]
  - user: "it"
    parse: {intent: none, confidence: 0.2}
    expect: [{say: question, awaiting: housing, contains: ["I don't know yet what you mean by \"it\"."]}]
  # No entity at all: the words name a housing by its label.
  - user: "take the EdelGold A+ one"
    parse: {intent: none, confidence: 0.2}
    expect: [{plan: 'engrave_housing(housing=edelgold_a_plus, text="skillmesh")'}]
  - refused: {cause: no_robot, message: "No robot can engrave."}
    expect: [{say: failure}]
  # A task the catalogue does not have.
  - user: "Make me a coffee"
    parse: {intent: make_coffee, confidence: 0.9}
    expect: [{say: rephrase, contains: ["\"make coffee\""]}]
  # A pronoun with no entity: a refused request leaves nothing to refer to...
  - user: "Move it to the Kuka cell"
    parse: {intent: move_object, confidence: 0.9, entities: [{slot: destination, value: kuka_cell, text: "Kuka cell"}]}
    expect: [{say: question, awaiting: object, contains: ["I don't know yet what you mean by \"it\". Which object should I move?"]}]
  - user: "the Berger Classic"
    parse: {intent: none, confidence: 0.3, entities: [{value: berger_classic, text: "Berger Classic"}]}
    expect: [{plan: "move_object(object=berger_classic, destination=kuka_cell)"}]
  - planned: [{robot: mobipick_1, skill: grab, location: storage, inputs: {object: berger_classic}}, {robot: mobipick_1, skill: move, location: kuka_cell, inputs: {object: berger_classic}}]
    expect: [{say: announce, contains: ["MobiPick brings the Berger Classic to the Kuka cell"]}, {submit: true}]
  # ...an accepted one does: the pronoun fills the missing required object.
  - user: "Now bring that"
    parse: {intent: bring_object, confidence: 0.85}
    expect: [{plan: "bring_object(object=berger_classic)"}]
