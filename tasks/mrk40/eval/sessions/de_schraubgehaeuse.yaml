# tuned: against — written blind on 2026-12-20; its turns were looked at while improving the
# dialogue the same day (household sessions are the never-tuned ones).
world: mrk40
lang: de
turns:
  - say: "Hallo, bring mir das Berger Classic"
    expect: { act: run, task: bring_object, args: { object: berger_classic } }
  - say: "und das Uhrwerk A3"
    expect: { act: run, task: bring_object, args: { object: precise_clock_a3 } }
  - say: "Ich hab das Uhrwerk selbst eingesetzt"
    expect: { act: ack }
  - say: "Jetzt brauch ich die passenden Schrauben fürs Gehäuse"
    expect: { act: run, task: hand_screws, args: { target: berger_classic } }
  - say: "Das Gehäuse muss danach noch auf Kratzer geprüft werden"
    expect: { act: run, task: inspect_object, args: { object: berger_classic, aspect: scratches } }
  - say: "Stopp, abbrechen!"
    expect: { act: cancel }
  - say: "Was machen die Roboter gerade?"
    expect: { act: answer }
