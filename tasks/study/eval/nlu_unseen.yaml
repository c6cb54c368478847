# tuned: against — the engine and templates were revised while looking at these sentences;
# their figures are not a measure of unseen phrasing (see nlu_blind.yaml).
# Second held-out set for the study scenario, written after the template revision of Dec 2026
# and held out at first; looked at since, so now tuned-against. Same format as nlu.yaml.
- { text: "Get me a cube please", lang: en, intent: bring_object, entities: { object: cube } }
- { text: "I need another sphere", lang: en, intent: bring_object, entities: { object: ball } }
- { text: "Could you bring a ball to the workbench?", lang: en, intent: bring_object, entities: { object: ball } }
- { text: "Hol mir einen Würfel", lang: de, intent: bring_object, entities: { object: cube } }
- { text: "Ich brauche noch eine Kugel", lang: de, intent: bring_object, entities: { object: ball } }
- { text: "Gib mir bitte einen Quader", lang: de, intent: bring_object, entities: { object: cube } }
- { text: "Paint the ball white", lang: en, intent: paint_object, entities: { object: ball, colour: white } }
- { text: "Make the cube grey please", lang: en, intent: paint_object, entities: { object: cube, colour: grey } }
- { text: "Could you colour it blue?", lang: en, intent: paint_object, entities: { object: "@it", colour: blue } }
- { text: "I want a green block", lang: en, intent: paint_object, entities: { object: cube, colour: green } }
- { text: "Lackiere die Kugel weiß", lang: de, intent: paint_object, entities: { object: ball, colour: white } }
- { text: "Mal den Quader gelb an", lang: de, intent: paint_object, entities: { object: cube, colour: yellow } }
- { text: "Färbe es rot", lang: de, intent: paint_object, entities: { object: "@it", colour: red } }
- { text: "Glue the sphere to the right", lang: en, intent: glue_object, entities: { object: ball, direction: right } }
- { text: "Attach the cube on top with glue", lang: en, intent: glue_object, entities: { object: cube, direction: top } }
- { text: "Please glue it at the bottom", lang: en, intent: glue_object, entities: { object: "@it", direction: bottom } }
- { text: "Kleb den Würfel oben an", lang: de, intent: glue_object, entities: { object: cube, direction: top } }
- { text: "Die Kugel bitte rechts ankleben", lang: de, intent: glue_object, entities: { object: ball, direction: right } }
- { text: "Screw the ball on top", lang: en, intent: screw_object, entities: { object: ball, direction: top } }
- { text: "Fasten the cube to the left with screws", lang: en, intent: screw_object, entities: { object: cube, direction: left } }
- { text: "Screw it at the bottom please", lang: en, intent: screw_object, entities: { object: "@it", direction: bottom } }
- { text: "Schraub die Kugel links an", lang: de, intent: screw_object, entities: { object: ball, direction: left } }
- { text: "Den Würfel bitte unten anschrauben", lang: de, intent: screw_object, entities: { object: cube, direction: bottom } }
- { text: "Ship my workpiece", lang: en, intent: ship_workpiece, entities: {} }
- { text: "The workpiece is finished, send it to the customer", lang: en, intent: ship_workpiece, entities: {} }
- { text: "Schick das Werkstück an den Kunden", lang: de, intent: ship_workpiece, entities: {} }
- { text: "Das Werkstück ist fertig", lang: de, intent: ship_workpiece, entities: {} }
- { text: "Tell me a joke", lang: en, intent: none, entities: {} }
- { text: "What is your name?", lang: en, intent: none, entities: {} }
- { text: "Wie geht es dir?", lang: de, intent: none, entities: {} }
