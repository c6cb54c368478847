# tuned: never — written blind on 2026-12-20 from the world description only (KB ids, labels,
# task names and parameters); never used to tune templates or engine.
# --- English: bring_object
- { text: "Bring me ball 3, please", lang: en, intent: bring_object, entities: { object: ball_3 } }
- { text: "Could you fetch cbue 5 from the warehouse?", lang: en, intent: bring_object, entities: { object: cube_5 } }
- { text: "I need a ball at my place", lang: en, intent: bring_object, entities: { object: ball } }
- { text: "cube, please", lang: en, intent: bring_object, entities: { object: cube } }
- { text: "Would you mind bringing me a block?", lang: en, intent: bring_object, entities: { object: cube } }
- { text: "Get me ball number 1", lang: en, intent: bring_object, entities: { object: ball_1 } }
- { text: "I'd like another sphere", lang: en, intent: bring_object, entities: { object: ball } }
- { text: "Bring me a new piece from the shelf", lang: en, intent: bring_object, entities: { object: study_piece } }
# --- English: paint_object
- { text: "Paint ball 2 red", lang: en, intent: paint_object, entities: { object: ball_2, colour: red } }
- { text: "Could you paint a cube blue for me?", lang: en, intent: paint_object, entities: { object: cube, colour: blue } }
- { text: "I need a yellow ball", lang: en, intent: paint_object, entities: { object: ball, colour: yellow } }
- { text: "Please paint cube 4 white", lang: en, intent: paint_object, entities: { object: cube_4, colour: white } }
- { text: "Make ball 6 green", lang: en, intent: paint_object, entities: { object: ball_6, colour: green } }
- { text: "Can the painter do cube 1 in grey?", lang: en, intent: paint_object, entities: { object: cube_1, colour: grey } }
- { text: "Paint the block gray", lang: en, intent: paint_object, entities: { object: cube, colour: grey } }
- { text: "Paint ball 5", lang: en, intent: paint_object, entities: { object: ball_5 } }
# --- English: glue_object
- { text: "Glue cube 3 to the right", lang: en, intent: glue_object, entities: { object: cube_3, direction: right } }
- { text: "Please glue a ball on top", lang: en, intent: glue_object, entities: { object: ball, direction: top } }
- { text: "Glue ball 4 to the left of the last piece", lang: en, intent: glue_object, entities: { object: ball_4, direction: left } }
- { text: "Could you glue the cube underneath?", lang: en, intent: glue_object, entities: { object: cube, direction: bottom } }
- { text: "Stick ball 1 on the right side with glue", lang: en, intent: glue_object, entities: { object: ball_1, direction: right } }
- { text: "glue it below", lang: en, intent: glue_object, entities: { direction: bottom } }
- { text: "I'd like cube 6 glued to the left", lang: en, intent: glue_object, entities: { object: cube_6, direction: left } }
# --- English: screw_object
- { text: "Screw cube 2 to the left", lang: en, intent: screw_object, entities: { object: cube_2, direction: left } }
- { text: "Scerw the ball on top", lang: en, intent: screw_object, entities: { object: ball, direction: top } }
- { text: "Screw ball 6 on beneath the last one", lang: en, intent: screw_object, entities: { object: ball_6, direction: bottom } }
- { text: "Please screw a cube to the right of the last one", lang: en, intent: screw_object, entities: { object: cube, direction: right } }
- { text: "Screw cube 1 at the bottom", lang: en, intent: screw_object, entities: { object: cube_1, direction: bottom } }
- { text: "Would you mind screwing the sphere on the left side?", lang: en, intent: screw_object, entities: { object: ball, direction: left } }
- { text: "Attach cube 5 to the right with screws", lang: en, intent: screw_object, entities: { object: cube_5, direction: right } }
# --- English: ship_workpiece
- { text: "Ship the workpiece to the customer", lang: en, intent: ship_workpiece, entities: {} }
- { text: "I'm done, send it to the customer", lang: en, intent: ship_workpiece, entities: {} }
- { text: "The structure is finished, please ship it", lang: en, intent: ship_workpiece, entities: {} }
- { text: "Ship it", lang: en, intent: ship_workpiece, entities: {} }
- { text: "Could you send my workpiece off?", lang: en, intent: ship_workpiece, entities: {} }
- { text: "Off to the post with it", lang: en, intent: ship_workpiece, entities: {} }
# --- English: out-of-scope robot commands
- { text: "Sand cube 3", lang: en, intent: none, entities: {} }
- { text: "Drill a hole into ball 2", lang: en, intent: none, entities: {} }
- { text: "Polish the start piece", lang: en, intent: none, entities: {} }
- { text: "Stack the cubes in the warehouse", lang: en, intent: none, entities: {} }
- { text: "Count the balls on the shelf", lang: en, intent: none, entities: {} }
- { text: "Throw ball 4 in the bin", lang: en, intent: none, entities: {} }
- { text: "Rotate the workpiece by 90 degrees", lang: en, intent: none, entities: {} }
- { text: "Transporter, spin around", lang: en, intent: none, entities: {} }
- { text: "Weld cube 5 to the right", lang: en, intent: none, entities: {} }
- { text: "Charge the transporter", lang: en, intent: none, entities: {} }
- { text: "This is the kitchen", lang: en, intent: none, entities: {} }
# --- English: small talk
- { text: "Hello!", lang: en, intent: none, entities: {} }
- { text: "How long does this study take?", lang: en, intent: none, entities: {} }
- { text: "Thanks, that looks great", lang: en, intent: none, entities: {} }
- { text: "I'm a bit tired today", lang: en, intent: none, entities: {} }
# --- English: unknown mentions
- { text: "Paint ball 2 purple", lang: en, intent: paint_object, entities: { object: ball_2 }, unknown: { colour: "purple" } }
- { text: "Bring me a pyramid", lang: en, intent: bring_object, entities: {}, unknown: { object: "pyramid" } }
- { text: "Glue the cylinder on the left", lang: en, intent: glue_object, entities: { direction: left }, unknown: { object: "cylinder" } }
- { text: "Paint the cube orange", lang: en, intent: paint_object, entities: { object: cube }, unknown: { colour: "orange" } }
- { text: "Screw ball 7 on top", lang: en, intent: screw_object, entities: { direction: top }, unknown: { object: "ball 7" } }
- { text: "Glue cube 1 in front", lang: en, intent: glue_object, entities: { object: cube_1 }, unknown: { direction: "in front" } }
# --- German: bring_object
- { text: "Bring mir bitte Kugle 2", lang: de, intent: bring_object, entities: { object: ball_2 } }
- { text: "Kannst du mir Würfel 4 aus dem Lager holen?", lang: de, intent: bring_object, entities: { object: cube_4 } }
- { text: "Ich brauche eine Kugel an meinem Arbeitsplatz", lang: de, intent: bring_object, entities: { object: ball } }
- { text: "Wuerfel bitte", lang: de, intent: bring_object, entities: { object: cube } }
- { text: "Hol mir mal einen Klotz", lang: de, intent: bring_object, entities: { object: cube } }
- { text: "Könntest du mir einen Quader bringen?", lang: de, intent: bring_object, entities: { object: cube } }
- { text: "Kugel 5 hierher, bitte", lang: de, intent: bring_object, entities: { object: ball_5 } }
- { text: "Ich hätte gern noch einen Ball", lang: de, intent: bring_object, entities: { object: ball } }
# --- German: paint_object
- { text: "Lackiere Kugel 1 rot", lang: de, intent: paint_object, entities: { object: ball_1, colour: red } }
- { text: "Kannst du einen Würfel blau anmalen?", lang: de, intent: paint_object, entities: { object: cube, colour: blue } }
- { text: "Würfel 3 soll grün lackiert werden", lang: de, intent: paint_object, entities: { object: cube_3, colour: green } }
- { text: "Mal die Kugel gelb an", lang: de, intent: paint_object, entities: { object: ball, colour: yellow } }
- { text: "Bitte Kugel 6 weiß lackieren", lang: de, intent: paint_object, entities: { object: ball_6, colour: white } }
- { text: "Ich brauche einen grauen Würfel", lang: de, intent: paint_object, entities: { object: cube, colour: grey } }
- { text: "Streich den Block weiss", lang: de, intent: paint_object, entities: { object: cube, colour: white } }
- { text: "Kugel 4 bitte schwarz lackieren", lang: de, intent: paint_object, entities: { object: ball_4, colour: black } }
# --- German: glue_object
- { text: "Kleb Würfel 2 nach rechts", lang: de, intent: glue_object, entities: { object: cube_2, direction: right } }
- { text: "Bitte eine Kugel oben ankleben", lang: de, intent: glue_object, entities: { object: ball, direction: top } }
- { text: "Kugel 3 soll links angeklebt werden", lang: de, intent: glue_object, entities: { object: ball_3, direction: left } }
- { text: "Kannst du den Würfel darunter kleben?", lang: de, intent: glue_object, entities: { object: cube, direction: bottom } }
- { text: "Klebe Würfel 5 rechts an das zuletzt angebaute Teil", lang: de, intent: glue_object, entities: { object: cube_5, direction: right } }
- { text: "unten ankleben", lang: de, intent: glue_object, entities: { direction: bottom } }
- { text: "Den Klotz bitte nach oben kleben", lang: de, intent: glue_object, entities: { object: cube, direction: top } }
# --- German: screw_object
- { text: "Schraub Würfel 1 nach links", lang: de, intent: screw_object, entities: { object: cube_1, direction: left } }
- { text: "Die Kugel soll oben angeschraubt werden", lang: de, intent: screw_object, entities: { object: ball, direction: top } }
- { text: "Könntest du Kugel 2 unten anschrauben?", lang: de, intent: screw_object, entities: { object: ball_2, direction: bottom } }
- { text: "Bitte einen Würfel rechts festschrauben", lang: de, intent: screw_object, entities: { object: cube, direction: right } }
- { text: "Würfel 6 nach unten schrauben", lang: de, intent: screw_object, entities: { object: cube_6, direction: bottom } }
- { text: "Schraube den Ball links an", lang: de, intent: screw_object, entities: { object: ball, direction: left } }
- { text: "Kugel 4 rechts anschrauben, bitte", lang: de, intent: screw_object, entities: { object: ball_4, direction: right } }
# --- German: ship_workpiece
- { text: "Schick das Werkstück zum Kunden", lang: de, intent: ship_workpiece, entities: {} }
- { text: "Ich bin fertig, bitte versenden", lang: de, intent: ship_workpiece, entities: {} }
- { text: "Das Werkstück soll an den Kunden verschickt werden", lang: de, intent: ship_workpiece, entities: {} }
- { text: "Ab zur Post damit", lang: de, intent: ship_workpiece, entities: {} }
- { text: "Kannst du mein Werkstück versenden?", lang: de, intent: ship_workpiece, entities: {} }
- { text: "Versand bitte", lang: de, intent: ship_workpiece, entities: {} }
# --- German: out-of-scope robot commands
- { text: "Schleif Würfel 3 ab", lang: de, intent: none, entities: {} }
- { text: "Bohr ein Loch in Kugel 2", lang: de, intent: none, entities: {} }
- { text: "Polier das Anfangsstück", lang: de, intent: none, entities: {} }
- { text: "Stapel die Würfel im Lager", lang: de, intent: none, entities: {} }
- { text: "Zähl die Kugeln im Regal", lang: de, intent: none, entities: {} }
- { text: "Wirf Kugel 4 in den Müll", lang: de, intent: none, entities: {} }
- { text: "Dreh das Werkstück um 90 Grad", lang: de, intent: none, entities: {} }
- { text: "Transporter, dreh dich im Kreis", lang: de, intent: none, entities: {} }
- { text: "Schweiß Würfel 5 rechts an", lang: de, intent: none, entities: {} }
- { text: "Lade den Transporter auf", lang: de, intent: none, entities: {} }
- { text: "Das hier ist die Küche", lang: de, intent: none, entities: {} }
# --- German: small talk
- { text: "Hallo!", lang: de, intent: none, entities: {} }
- { text: "Wie lange dauert die Studie noch?", lang: de, intent: none, entities: {} }
- { text: "Danke, sieht super aus", lang: de, intent: none, entities: {} }
- { text: "Ich bin heute etwas müde", lang: de, intent: none, entities: {} }
# --- German: unknown mentions
- { text: "Lackiere Kugel 2 lila", lang: de, intent: paint_object, entities: { object: ball_2 }, unknown: { colour: "lila" } }
- { text: "Bring mir eine Pyramide", lang: de, intent: bring_object, entities: {}, unknown: { object: "Pyramide" } }
- { text: "Kleb den Zylinder links an", lang: de, intent: glue_object, entities: { direction: left }, unknown: { object: "Zylinder" } }
- { text: "Mal den Würfel orange an", lang: de, intent: paint_object, entities: { object: cube }, unknown: { colour: "orange" } }
- { text: "Schraub Kugel 8 oben an", lang: de, intent: screw_object, entities: { direction: top }, unknown: { object: "Kugel 8" } }
- { text: "Kleb Würfel 3 vorne an", lang: de, intent: glue_object, entities: { object: cube_3 }, unknown: { direction: "vorne" } }
