# tuned: never — written blind on 2026-12-20
world: household
lang: en
turns:
  - say: "could you bring me a cup?"
    expect: { act: ask }          # red cup, blue cup, grandma's teacup
  - say: "the red one"
    expect: { act: run, task: bring_object, args: { object: red_cup } }
  - say: "no sorry, the blue one"
    expect: { act: run, task: bring_object, args: { object: blue_cup } }
  - say: "what can you do?"
    expect: { act: answer }
  - say: "Kiwi, go to the kids room"
    expect: { act: run, task: go_to, args: { destination: kids_room } }
  - say: "is Anna's phone charged?"
    expect: { act: run, task: inspect_object, args: { object: anna_phone, aspect: charged } }
  - say: "sand down Anna's desk"
    expect: { act: refuse }
