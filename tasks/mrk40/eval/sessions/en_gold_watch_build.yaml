# tuned: against — written blind on 2026-12-20; its turns were looked at while improving the
# dialogue the same day (household sessions are the never-tuned ones).
world: mrk40
lang: en
turns:
  - say: "Good morning! I'm building the EdelGold B+ today, could you bring me that housing?"
    expect: { act: run, task: bring_object, args: { object: edelgold_b_plus } }
  - say: "and the Precise Clock B2 as well"
    expect: { act: run, task: bring_object, args: { object: precise_clock_b2 } }
  - say: "glue the clockwork into the housing"
    expect: { act: run, task: glue_parts, args: { part: precise_clock_b2, target: edelgold_b_plus } }
  - say: "now the 40 mm cover glass on top of it"
    expect: { act: run, task: glue_parts, args: { part: crystalclear_40mm, target: edelgold_b_plus } }
  - say: "inspect it for fingerprints"
    expect: { act: run, task: inspect_object, args: { object: edelgold_b_plus, aspect: fingerprints } }
  - say: "thanks, that's it for now"
    expect: { act: ack }
