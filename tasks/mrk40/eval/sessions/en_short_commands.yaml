# tuned: against — written blind on 2026-12-20; its turns were looked at while improving the
# dialogue the same day (household sessions are the never-tuned ones).
world: mrk40
lang: en
turns:
  - say: "steel band please"
    expect: { act: run, task: bring_object, args: { object: steel_band } }
  - say: "and the black one"
    expect: { act: run, task: bring_object, args: { object: black_leather_band } }
  - say: "a housing"
    expect: { act: ask }          # five housings
  - say: "the steel one"
    expect: { act: run, task: bring_object, args: { object: berger_classic } }
  - say: "screws for it"
    expect: { act: run, task: hand_screws, args: { target: berger_classic } }
  - say: "cancel"
    expect: { act: cancel }
  - say: "spin around"
    expect: { act: refuse }
