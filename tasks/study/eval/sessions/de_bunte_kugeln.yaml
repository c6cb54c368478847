# tuned: against — written blind on 2026-12-20; its turns were looked at while improving the
# dialogue the same day (household sessions are the never-tuned ones).
# Struktur: Anfangsstück | rote Kugel links daneben | blaue Kugel oben auf der roten
world: study
lang: de
turns:
  - say: "Ich brauche eine rote Kugel"
    expect: { act: run, task: paint_object, args: { object: ball, colour: red } }
  - say: "kleb sie links dran"
    expect: { act: run, task: glue_object, args: { object: ball, direction: left } }
  - say: "noch eine, aber in blau"
    expect: { act: run, task: paint_object, args: { object: ball, colour: blue } }
  - say: "schraub die oben drauf"
    expect: { act: run, task: screw_object, args: { object: ball, direction: top } }
  - say: "Mal mir einen Würfel lila an"
    expect: { act: refuse }       # lila gibt es nicht
  - say: "Wie viele Kugeln sind noch im Lager?"
    expect: { act: answer }
