# tuned: against — written blind on 2026-12-20; its turns were looked at while improving the
# dialogue the same day (household sessions are the never-tuned ones).
world: mrk40
lang: de
turns:
  - say: "Moin! Bring mir bitte ein Armband."
    expect: { act: ask }          # drei Armbänder: welches?
  - say: "das aus Leder"
    expect: { act: ask }          # braun oder schwarz?
  - say: "das schwarze"
    expect: { act: run, task: bring_object, args: { object: black_leather_band } }
  - say: "nein, doch lieber das braune"
    expect: { act: run, task: bring_object, args: { object: brown_leather_band } }
  - say: "Wo liegt eigentlich das Stahlarmband?"
    expect: { act: answer, mentions: [storage] }
  - say: "Schleif das Stahlarmband ein bisschen ab"
    expect: { act: refuse }
