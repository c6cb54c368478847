# tuned: never — written blind on 2026-12-20
world: household
lang: de
turns:
  - say: "Papa braucht den Schraubenzieher"
    expect: { act: run, task: take_object, args: { object: screwdriver, person: papa } }
  - say: "und das Maßband auch"
    expect: { act: run, task: take_object, args: { object: tape_measure, person: papa } }
  - say: "Mach das Garagenlicht an"
    expect: { act: run, task: switch_on, args: { device: garage_light } }
  - say: "Bohr ein Loch in die Wand"
    expect: { act: refuse }
  - say: "Ich hab das Regal selbst aufgehängt"
    expect: { act: ack }
  - say: "Bring den Werkzeugkasten zurück ins Garagenregal"
    expect: { act: run, task: put_object, args: { object: toolbox, destination: garage_shelf } }
  - say: "Ist der Akkuschrauber geladen?"
    expect: { act: run, task: inspect_object, args: { object: cordless_drill, aspect: charged } }
