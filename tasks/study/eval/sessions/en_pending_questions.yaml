# tuned: against — written blind on 2026-12-20; its turns were looked at while improving the
# dialogue the same day (household sessions are the never-tuned ones).
world: study
lang: en
turns:
  - say: "paint a cube"
    expect: { act: ask }          # which colour?
  - say: "green"
    expect: { act: run, task: paint_object, args: { object: cube, colour: green } }
  - say: "glue it"
    expect: { act: ask }          # which side?
  - say: "on second thought, bring me a ball first"
    expect: { act: run, task: bring_object, args: { object: ball } }
  - say: "screw the ball underneath"
    expect: { act: run, task: screw_object, args: { object: ball, direction: bottom } }
  - say: "stop that"
    expect: { act: cancel }
  - say: "sand the cube instead"
    expect: { act: refuse }
