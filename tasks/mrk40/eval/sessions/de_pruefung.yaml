# tuned: against — written blind on 2026-12-20; its turns were looked at while improving the
# dialogue the same day (household sessions are the never-tuned ones).
world: mrk40
lang: de
turns:
  - say: "Prüf mal das Goldgehäuse"
    expect: { act: run, task: inspect_object, args: { object: edelgold_b_minus } }
  - say: "und jetzt noch auf Dellen"
    expect: { act: run, task: inspect_object, args: { object: edelgold_b_minus, aspect: dents } }
  - say: "dasselbe nochmal mit dem Silbergehäuse"
    expect: { act: run, task: inspect_object, args: { object: silverline_c2, aspect: dents } }
  - say: "Bring es danach zum Versandtisch"
    expect: { act: run, task: move_object, args: { object: silverline_c2, destination: shipping } }
  - say: "Polier es bitte auch noch"
    expect: { act: refuse }
  - say: "Okay, danke dir!"
    expect: { act: ack }
