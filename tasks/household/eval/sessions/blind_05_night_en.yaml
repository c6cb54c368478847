# tuned: never — written blind on 2026-12-20
world: household
lang: en
turns:
  - say: "switch off the kitchen light"
    expect: { act: run, task: switch_off, args: { device: kitchen_light } }
  - say: "and the same in the bathroom"
    expect: { act: run, task: switch_off, args: { device: bathroom_light } }
  - say: "close the front door please"
    expect: { act: run, task: close_object, args: { object: front_door } }
  - say: "and the balcony door"
    expect: { act: run, task: close_object, args: { object: balcony_door } }
  - say: "turn on a light for me"
    expect: { act: ask }          # many different lamps
  - say: "the bedside lamp"
    expect: { act: run, task: switch_on, args: { device: bedside_lamp } }
  - say: "what are the robots doing?"
    expect: { act: answer }
