# tuned: against — written blind on 2026-12-20; its turns were looked at while improving the
# dialogue the same day (household sessions are the never-tuned ones).
# Struktur: Anfangsstück | Kugel unten | Kugel rechts davon | Würfel (vom Werker) oben
world: study
lang: de
turns:
  - say: "Hallo! Kleb eine Kugel an"
    expect: { act: ask }          # welche Seite?
  - say: "unten"
    expect: { act: run, task: glue_object, args: { object: ball, direction: bottom } }
  - say: "noch eine Kugel, rechts daneben"
    expect: { act: run, task: glue_object, args: { object: ball, direction: right } }
  - say: "Wie viele Würfel liegen noch im Regal?"
    expect: { act: answer }
  - say: "Bohr mal ein Loch ins Werkstück"
    expect: { act: refuse }
  - say: "Ich habe selbst einen Würfel oben angeschraubt"
    expect: { act: ack }
  - say: "Das Werkstück ist fertig, bitte verschicken"
    expect: { act: run, task: ship_workpiece, args: {} }
