# tuned: against — written blind on 2026-12-20; its turns were looked at while improving the
# dialogue the same day (household sessions are the never-tuned ones).
# structure: start piece | yellow ball 1 glued on the left by the worker | cube screwed below it
world: study
lang: en
turns:
  - say: "Good morning. Could you paint ball 1 yellow?"
    expect: { act: run, task: paint_object, args: { object: ball_1, colour: yellow } }
  - say: "I glued it on the left myself"
    expect: { act: ack }
  - say: "now screw a cube on top"
    expect: { act: run, task: screw_object, args: { object: cube, direction: top } }
  - say: "no, the other way round, underneath"
    expect: { act: run, task: screw_object, args: { object: cube, direction: bottom } }
  - say: "what are the robots doing right now?"
    expect: { act: answer }
  - say: "thanks!"
    expect: { act: ack }
