# tuned: never — written blind on 2026-12-20
world: household
lang: de
turns:
  - say: "Mach mal den Fernseher an"
    expect: { act: run, task: switch_on, args: { device: tv } }
  - say: "und das Licht im Wohnzimmer aus"
    expect: { act: run, task: switch_off, args: { device: living_room_light } }
  - say: "Wo ist eigentlich die Fernbedienung?"
    expect: { act: answer, mentions: [sofa] }
  - say: "Bring sie mir bitte"
    expect: { act: run, task: bring_object, args: { object: remote_control } }
  - say: "Nee, lass gut sein, ich hol sie selbst"
    expect: { act: cancel }
  - say: "Mach die Vorhänge zu"
    expect: { act: run, task: close_object, args: { object: living_room_curtains } }
  - say: "Kannst du Opa einen Kaffee kochen?"
    expect: { act: refuse }
