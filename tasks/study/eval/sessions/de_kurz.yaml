# tuned: against — written blind on 2026-12-20; its turns were looked at while improving the
# dialogue the same day (household sessions are the never-tuned ones).
# Struktur: Anfangsstück | Würfel rechts | noch ein Würfel rechts davon
world: study
lang: de
turns:
  - say: "Würfel bitte"
    expect: { act: run, task: bring_object, args: { object: cube } }
  - say: "rechts ankleben"
    expect: { act: run, task: glue_object, args: { object: cube, direction: right } }
  - say: "noch einer"
    expect: { act: run, task: glue_object, args: { object: cube, direction: right } }
  - say: "Was kannst du alles?"
    expect: { act: answer }
  - say: "Dreh dich mal im Kreis"
    expect: { act: refuse }
  - say: "Fertig. Ab zum Kunden damit."
    expect: { act: run, task: ship_workpiece, args: {} }
