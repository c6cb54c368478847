# Further enquiry (thesis §5.2.4) in German, study scenario: a missing parameter is asked (the
# task gives no question for `destination`, so a generated one), a colour is no answer to a
# location question, a bare answer fills it whatever intent the NLU reads into it; a choice is
# answered by its label alone; a direction is no colour.
world: study
extra_tasks:
  - id: place_object
    callable: true
    nodes:
      - id: start
        type: entry
        parameters:
          - {name: object, type: instance, concepts: [GraspableEntity]}
          - {name: destination, type: location}
      - {id: done, type: end}
steps:
  # move_object is a subtask: no worker may call it.
  - user: "Beweg die Kugel"
    parse: {intent: move_object, confidence: 0.9, lang: de, entities: [{slot: object, value: ball, text: Kugel}]}
    expect: [{say: rephrase, contains: ["„move object“", "keine Aufgabe"]}]
  - user: "Stell die Kugel ab"
    parse: {intent: place_object, confidence: 0.9, lang: de, entities: [{slot: object, value: ball, text: Kugel}]}
    expect: [{say: question, awaiting: destination, contains: ["Welcher Ort (destination)?"]}]
    expectation: "parameter:destination"
  - user: "rot"
    parse: {intent: paint_object, confidence: 0.45, lang: de, entities: [{slot: colour, value: red, text: rot}]}
    expect: [{say: question, awaiting: destination, contains: ["Rot (Farbe) passt hier nicht, gefragt ist ein Ort.", "Welcher Ort (destination)?"]}]
    expectation: "parameter:destination"
  - user: "äh"
    parse: {intent: none, confidence: 0.2, lang: de}
    expect: [{say: question, awaiting: destination, contains: ["Das habe ich nicht verstanden. Welcher Ort (destination)?"]}]
  - user: "zur Lackierstation"
    parse: {intent: glue_object, confidence: 0.3, lang: de, entities: [{value: paint_station, text: Lackierstation}]}
    expect: [{plan: "place_object(object=ball_1, destination=paint_station)"}]
    expectation: request
  - planned:
      - {robot: transporter_1, skill: grab, location: warehouse, inputs: {object: ball_1}}
      - {robot: transporter_1, skill: move, location: paint_station, inputs: {object: ball_1}}
    expect: [{say: announce, contains: ["Transporter bringt Kugel 1 zum Ort „Lackierstation“"]}, {submit: true}]
  - submitted: m1
  - job: {id: m1, state: succeeded}
    expect: [{say: done, contains: ["Erledigt: „place object“ ausführen (destination: Lackierstation, object: Kugel 1)."]}]

  # The colour is asked with the task's own question and answered by its label.
  - user: "Mal es an"
    parse: {intent: paint_object, confidence: 0.85, lang: de, entities: [{slot: object, value: "@it", text: es}]}
    expect: [{say: question, awaiting: colour, asks: [paint_object, colour]}]
  - user: "links"
    parse: {intent: glue_object, confidence: 0.5, lang: de, entities: [{slot: direction, value: left, text: links}]}
    expect: [{say: question, awaiting: colour, contains: ["Links (Richtung) passt hier nicht, gefragt ist eins von rot, grün, blau, gelb"], asks: [paint_object, colour]}]
  - user: "lila"
    parse: {intent: none, confidence: 0.1, lang: de, entities: [{slot: colour, value: lilac, text: lila}]}
    expect: [{say: question, awaiting: colour, contains: ["„lila“ ist keine der Möglichkeiten"]}]
  - user: "blau bitte"
    parse: {intent: none, confidence: 0.2, lang: de}
    expect: [{plan: "paint_object(object=ball_1, colour=blue)"}]
  # Snake rule in German words: links → left of the start piece.
  - refused: {cause: no_robot, message: "No robot can paint right now."}
    expect: [{say: failure, contains: ["Das kann gerade kein Roboter ausführen."]}]
    expectation: request
  - user: "Kleb die Kugel links an"
    parse: {intent: glue_object, confidence: 0.9, lang: de, entities: [{slot: object, value: ball, text: Kugel}, {slot: direction, value: left, text: links}]}
    expect: [{plan: "glue_object(object=ball_1, direction=left, grid_x=-1, grid_y=0)"}]
