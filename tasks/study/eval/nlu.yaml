# tuned: against — the engine and templates were revised while looking at these sentences;
# their figures are not a measure of unseen phrasing (see nlu_blind.yaml).
# Held-out NLU evaluation set for the study scenario (thesis ch. 8, Appendix A.1): balls and
# cubes, painted, glued or screwed to the workpiece left/right/top/bottom, workpiece shipped.
# Written apart from the task templates (other words and sentence shapes, both languages,
# some out-of-domain sentences with intent `none`).
# Format: list of {text, lang, intent, entities: {slot: value}}; `@it` = the object last
# interacted with, `@workpiece` = the current workpiece (grounded by the dialogue, §5.2.5).
- { text: "Bring me a ball", lang: en, intent: bring_object, entities: { object: ball } }
- { text: "Could I get a cube from the warehouse?", lang: en, intent: bring_object, entities: { object: cube } }
- { text: "Deliver one more sphere to my bench", lang: en, intent: bring_object, entities: { object: ball } }
- { text: "I'd like to have a block here", lang: en, intent: bring_object, entities: { object: cube } }
- { text: "Fetch a new ball for me please", lang: en, intent: bring_object, entities: { object: ball } }
- { text: "A cube, please", lang: en, intent: bring_object, entities: { object: cube } }
- { text: "Bring mir eine Kugel", lang: de, intent: bring_object, entities: { object: ball } }
- { text: "Ich hätte gerne noch einen Würfel", lang: de, intent: bring_object, entities: { object: cube } }
- { text: "Kannst du mir einen Klotz aus dem Lager holen?", lang: de, intent: bring_object, entities: { object: cube } }
- { text: "Liefer mir bitte eine neue Kugel", lang: de, intent: bring_object, entities: { object: ball } }
- { text: "Noch einen Quader bitte", lang: de, intent: bring_object, entities: { object: cube } }
- { text: "Colour the cube red", lang: en, intent: paint_object, entities: { object: cube, colour: red } }
- { text: "Can you please paint the cube red", lang: en, intent: paint_object, entities: { object: cube, colour: red } }
- { text: "The cube should be coloured red", lang: en, intent: paint_object, entities: { object: cube, colour: red } }
- { text: "Paint it green", lang: en, intent: paint_object, entities: { object: "@it", colour: green } }
- { text: "Give the ball a blue coat of paint", lang: en, intent: paint_object, entities: { object: ball, colour: blue } }
- { text: "I want the sphere to be yellow", lang: en, intent: paint_object, entities: { object: ball, colour: yellow } }
- { text: "Spray the block yellow", lang: en, intent: paint_object, entities: { object: cube, colour: yellow } }
- { text: "Turn the ball red please", lang: en, intent: paint_object, entities: { object: ball, colour: red } }
- { text: "Mal die Kugel grün an", lang: de, intent: paint_object, entities: { object: ball, colour: green } }
- { text: "Färbe den Würfel blau", lang: de, intent: paint_object, entities: { object: cube, colour: blue } }
- { text: "Der Würfel soll rot sein", lang: de, intent: paint_object, entities: { object: cube, colour: red } }
- { text: "Lackier sie gelb", lang: de, intent: paint_object, entities: { object: "@it", colour: yellow } }
- { text: "Ich hätte die Kugel gerne in Blau", lang: de, intent: paint_object, entities: { object: ball, colour: blue } }
- { text: "Streich den Klotz schwarz", lang: de, intent: paint_object, entities: { object: cube, colour: black } }
- { text: "Bitte die Kugel rot anmalen", lang: de, intent: paint_object, entities: { object: ball, colour: red } }
- { text: "Glue the ball on the left", lang: en, intent: glue_object, entities: { object: ball, direction: left } }
- { text: "Stick the cube to the right side of the workpiece", lang: en, intent: glue_object, entities: { object: cube, direction: right } }
- { text: "Put some glue on the sphere and attach it on top", lang: en, intent: glue_object, entities: { object: ball, direction: top } }
- { text: "Glue the red cube below", lang: en, intent: glue_object, entities: { object: cube, direction: bottom } }
- { text: "Attach it to the left using glue", lang: en, intent: glue_object, entities: { object: "@it", direction: left } }
- { text: "The ball goes on top, glue it there", lang: en, intent: glue_object, entities: { object: ball, direction: top } }
- { text: "Klebe die Kugel links an", lang: de, intent: glue_object, entities: { object: ball, direction: left } }
- { text: "Verklebe den Würfel oben mit dem Werkstück", lang: de, intent: glue_object, entities: { object: cube, direction: top } }
- { text: "Kleb den blauen Würfel rechts dran", lang: de, intent: glue_object, entities: { object: cube, direction: right } }
- { text: "Bitte die Kugel unten festkleben", lang: de, intent: glue_object, entities: { object: ball, direction: bottom } }
- { text: "Kleb es auf der linken Seite an", lang: de, intent: glue_object, entities: { object: "@it", direction: left } }
- { text: "Screw the cube on the right", lang: en, intent: screw_object, entities: { object: cube, direction: right } }
- { text: "Fasten the ball at the bottom with a screw", lang: en, intent: screw_object, entities: { object: ball, direction: bottom } }
- { text: "Bolt the green block on top of the workpiece", lang: en, intent: screw_object, entities: { object: cube, direction: top } }
- { text: "Screw it to the left side", lang: en, intent: screw_object, entities: { object: "@it", direction: left } }
- { text: "Mount the sphere underneath using screws", lang: en, intent: screw_object, entities: { object: ball, direction: bottom } }
- { text: "Schraub den Würfel rechts an", lang: de, intent: screw_object, entities: { object: cube, direction: right } }
- { text: "Verschraube die Kugel oben", lang: de, intent: screw_object, entities: { object: ball, direction: top } }
- { text: "Die gelbe Kugel bitte links anschrauben", lang: de, intent: screw_object, entities: { object: ball, direction: left } }
- { text: "Schraub es unten fest", lang: de, intent: screw_object, entities: { object: "@it", direction: bottom } }
- { text: "Befestige den Klotz mit einer Schraube auf der rechten Seite", lang: de, intent: screw_object, entities: { object: cube, direction: right } }
- { text: "Send the workpiece to the customer", lang: en, intent: ship_workpiece, entities: {} }
- { text: "I'm done, ship it", lang: en, intent: ship_workpiece, entities: {} }
- { text: "Post my finished piece to the client", lang: en, intent: ship_workpiece, entities: {} }
- { text: "The product is complete, send it off", lang: en, intent: ship_workpiece, entities: {} }
- { text: "Versende das Werkstück an den Kunden", lang: de, intent: ship_workpiece, entities: {} }
- { text: "Ich bin fertig, schick es ab", lang: de, intent: ship_workpiece, entities: {} }
- { text: "Das fertige Werkstück kann zur Post", lang: de, intent: ship_workpiece, entities: {} }
- { text: "Verschick mein Werkstück bitte", lang: de, intent: ship_workpiece, entities: {} }
- { text: "Hallo Roboter", lang: de, intent: none, entities: {} }
- { text: "What's the weather like?", lang: en, intent: none, entities: {} }
- { text: "Wie spät ist es gerade?", lang: de, intent: none, entities: {} }
- { text: "I am hungry", lang: en, intent: none, entities: {} }
- { text: "Erzähl mir etwas über Fußball", lang: de, intent: none, entities: {} }
- { text: "How many people work here?", lang: en, intent: none, entities: {} }
