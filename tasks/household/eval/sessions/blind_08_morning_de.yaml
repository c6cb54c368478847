# tuned: never — written blind on 2026-12-20
world: household
lang: de
turns:
  - say: "Hol mir eine Schüssel"
    expect: { act: ask }          # Suppenschüssel, Müslischale, Obstschale
  - say: "die Müslischale"
    expect: { act: run, task: bring_object, args: { object: cereal_bowl } }
  - say: "und das Müsli"
    expect: { act: run, task: bring_object, args: { object: cereal_box } }
  - say: "Was kannst du alles?"
    expect: { act: answer }
  - say: "Wo sind meine Schlüssel?"
    expect: { act: answer, mentions: [hall_table] }
  - say: "Bring sie mir"
    expect: { act: run, task: bring_object, args: { object: house_keys } }
  - say: "Mach bitte das Küchenfenster auf"
    expect: { act: run, task: open_object, args: { object: kitchen_window } }
  - say: "noch eins: das Schlafzimmerfenster auch"
    expect: { act: run, task: open_object, args: { object: bedroom_window } }
