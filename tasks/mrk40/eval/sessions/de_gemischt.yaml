# tuned: against — written blind on 2026-12-20; its turns were looked at while improving the
# dialogue the same day (household sessions are the never-tuned ones).
world: mrk40
lang: de
turns:
  - say: "Kannst du mir ein Deckglas bringen?"
    expect: { act: ask }          # 40 mm oder 45 mm?
  - say: "Das mit 40 Millimeter"
    expect: { act: run, task: bring_object, args: { object: crystalclear_40mm } }
  - say: "Bring mir noch ein Gehäuse"
    expect: { act: ask }
  - say: "Ach, vergiss es, bring lieber das Uhrwerk S1 zur Prüfstation"
    expect: { act: run, task: move_object, args: { object: swiss_motion_s1, destination: kuka_cell } }
  - say: "Das Deckglas hab ich selbst aufgeklebt"
    expect: { act: ack }
  - say: "Was kannst du eigentlich alles?"
    expect: { act: answer }
  - say: "Die fertige Uhr soll in den Versand"
    expect: { act: run, task: ship_object, args: { object: finished_wristwatch } }
