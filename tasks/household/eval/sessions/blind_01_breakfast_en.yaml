# tuned: never — written blind on 2026-12-20
world: household
lang: en
turns:
  - say: "Morning Robi, could you bring me the orange juice?"
    expect: { act: run, task: bring_object, args: { object: orange_juice } }
  - say: "and a glass"
    expect: { act: ask }          # water, wine, juice and beer glass are different things
  - say: "the small one"
    expect: { act: run, task: bring_object, args: { object: juice_glass } }
  - say: "is the blue cup clean?"
    expect: { act: run, task: inspect_object, args: { object: blue_cup, aspect: clean } }
  - say: "ok, take it to grandma"
    expect: { act: run, task: take_object, args: { object: blue_cup, person: grandma } }
  - say: "I've cleared the table myself already"
    expect: { act: ack }
