# tuned: against — written blind on 2026-12-20; its turns were looked at while improving the
# dialogue the same day (household sessions are the never-tuned ones).
# structure: start piece | red cube left | white cube below the red one
world: study
lang: en
turns:
  - say: "Bring me a pyramid"
    expect: { act: refuse }       # no pyramids in the warehouse
  - say: "okay then, a red cube"
    expect: { act: run, task: paint_object, args: { object: cube, colour: red } }
  - say: "glue it to the left"
    expect: { act: run, task: glue_object, args: { object: cube, direction: left } }
  - say: "another one, but white"
    expect: { act: run, task: paint_object, args: { object: cube, colour: white } }
  - say: "screw it below"
    expect: { act: run, task: screw_object, args: { object: cube, direction: bottom } }
  - say: "paint the whole thing pink"
    expect: { act: refuse }
  - say: "ship the workpiece"
    expect: { act: run, task: ship_workpiece, args: {} }
