# tuned: against — written blind on 2026-12-20; its turns were looked at while improving the
# dialogue the same day (household sessions are the never-tuned ones).
world: mrk40
lang: en
turns:
  - say: "Bring me a clockwork"
    expect: { act: ask }          # three clockworks exist
  - say: "actually, never mind - move the Crystalclear 45mm to the gluing station"
    expect: { act: run, task: move_object, args: { object: crystalclear_45mm, destination: yumi_cell } }
  - say: "Bring me the Edelgold A housing"
    expect: { act: confirm, task: bring_object, args: { object: edelgold_a_plus } }   # only A+ fits "A"
  - say: "no wait, first take the steel band to the Kuka cell"
    expect: { act: run, task: move_object, args: { object: steel_band, destination: kuka_cell } }
  - say: "what can you do?"
    expect: { act: answer }
  - say: "drill a hole into the SilverLine C2"
    expect: { act: refuse }
