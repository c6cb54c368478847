# tuned: never — written blind on 2026-12-20
world: household
lang: de
turns:
  - say: "Robi, bring Opa die Tabletten"
    expect: { act: confirm, task: take_object, args: { object: grandpa_pills, person: grandpa } }   # medicine: check it's his blood pressure pills
  - say: "Ach, mach erst mal den Wasserkocher an"
    expect: { act: run, task: switch_on, args: { device: kettle } }
  - say: "Die Tabletten hab ich Opa schon selber gegeben"
    expect: { act: ack }
  - say: "Wo ist Omas Teetasse?"
    expect: { act: answer, mentions: [sideboard] }
  - say: "Schau nach, ob sie sauber ist"
    expect: { act: run, task: inspect_object, args: { object: tea_cup, aspect: clean } }
  - say: "Und stell sie dann in die Spülmaschine"
    expect: { act: run, task: put_object, args: { object: tea_cup, destination: dishwasher } }
  - say: "Stopp, abbrechen!"
    expect: { act: cancel }
