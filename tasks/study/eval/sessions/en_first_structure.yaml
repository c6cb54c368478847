# tuned: against — written blind on 2026-12-20; its turns were looked at while improving the
# dialogue the same day (household sessions are the never-tuned ones).
# structure: start piece | ball glued right of it | cube screwed on top of the ball | cube screwed left of that cube
world: study
lang: en
turns:
  - say: "Hi! Bring me a ball, please"
    expect: { act: run, task: bring_object, args: { object: ball } }
  - say: "glue it to the right"
    expect: { act: run, task: glue_object, args: { object: ball, direction: right } }
  - say: "now a cube, screw it on top"
    expect: { act: run, task: screw_object, args: { object: cube, direction: top } }
  - say: "and another one to the left"
    expect: { act: run, task: screw_object, args: { object: cube, direction: left } }
  - say: "what colours can you paint?"
    expect: { act: answer, mentions: [red, green, blue] }
  - say: "done, send it to the customer"
    expect: { act: run, task: ship_workpiece, args: {} }
