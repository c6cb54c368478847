# tuned: against — written blind on 2026-12-20; its turns were looked at while improving the
# dialogue the same day (household sessions are the never-tuned ones).
# Struktur: Anfangsstück | Würfel 2 oben drauf | Kugel rechts davon (geklebt)
world: study
lang: de
turns:
  - say: "Bring mir bitte Würfel 2"
    expect: { act: run, task: bring_object, args: { object: cube_2 } }
  - say: "Schraub den oben drauf"
    expect: { act: run, task: screw_object, args: { object: cube_2, direction: top } }
  - say: "Und jetzt eine Kugel, die kommt nach rechts"
    expect: { act: ask }          # kleben oder schrauben?
  - say: "anschrauben"
    expect: { act: run, task: screw_object, args: { object: ball, direction: right } }
  - say: "nein, lieber kleben"
    expect: { act: run, task: glue_object, args: { object: ball, direction: right } }
  - say: "Wo ist das Anfangsstück?"
    expect: { act: answer, mentions: [workpiece_1] }
