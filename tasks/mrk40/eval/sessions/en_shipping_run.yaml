# tuned: against — written blind on 2026-12-20; its turns were looked at while improving the
# dialogue the same day (household sessions are the never-tuned ones).
world: mrk40
lang: en
turns:
  - say: "Hi! Move the EdelGold A+ from storage to the gluing station"
    expect: { act: run, task: move_object, args: { object: edelgold_a_plus, destination: yumi_cell } }
  - say: "and the 45 mm glass too"
    expect: { act: run, task: move_object, args: { object: crystalclear_45mm, destination: yumi_cell } }
  - say: "now glue the glass onto the housing"
    expect: { act: run, task: glue_parts, args: { part: crystalclear_45mm, target: edelgold_a_plus } }
  - say: "I put the steel band on myself"
    expect: { act: ack }
  - say: "the finished watch can go to shipping now"
    expect: { act: run, task: ship_object, args: { object: finished_wristwatch } }
  - say: "where is the Sawyer?"
    expect: { act: answer, mentions: [shipping] }
