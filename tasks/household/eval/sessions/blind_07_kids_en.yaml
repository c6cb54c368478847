# tuned: never — written blind on 2026-12-20
world: household
lang: en
turns:
  - say: "Kiwi, follow Ben"
    expect: { act: run, task: follow_person, args: { person: ben } }
  - say: "ok stop that"
    expect: { act: cancel }
  - say: "take Anna her teddy"
    expect: { act: run, task: take_object, args: { object: teddy_bear, person: anna } }
  - say: "and her Harry Potter book too"
    expect: { act: run, task: take_object, args: { object: harry_potter, person: anna } }
  - say: "find the squeaky toy"
    expect: { act: run, task: find_object, args: { object: dog_toy } }
  - say: "put it in the toy box"
    expect: { act: run, task: put_object, args: { object: dog_toy, destination: toy_box } }
  - say: "can you play football with Ben?"
    expect: { act: refuse }
