# tuned: against — written blind on 2026-12-20 from the world description only (KB ids, labels,
# task names and parameters); its misses were looked at on 2026-12-20 to improve the engine, so it is
# tuned-against now (nlu_blind2.yaml is the never-tuned set written the same way).
#
# ---------------- English ----------------
# bring_object
- { text: "Bring me a ball", lang: en, intent: bring_object, entities: { object: ball } }
- { text: "Could you get me a cube from the warehouse?", lang: en, intent: bring_object, entities: { object: cube } }
- { text: "I need ball 3 at my workbench", lang: en, intent: bring_object, entities: { object: ball_3 } }
- { text: "cube 5 please", lang: en, intent: bring_object, entities: { object: cube_5 } }
- { text: "Would you mind fetching a sphere for me?", lang: en, intent: bring_object, entities: { object: ball } }
- { text: "Right, now bring me a block", lang: en, intent: bring_object, entities: { object: cube } }
- { text: "Get me a black cube off the shelf", lang: en, intent: bring_object, entities: { object: cube } }
- { text: "For the next part I need a ball here", lang: en, intent: bring_object, entities: { object: ball } }
- { text: "bring me a cueb", lang: en, intent: bring_object, entities: { object: cube } }
# paint_object
- { text: "Paint a ball red", lang: en, intent: paint_object, entities: { object: ball, colour: red } }
- { text: "I need a blue cube", lang: en, intent: paint_object, entities: { object: cube, colour: blue } }
- { text: "Could you paint cube 2 yellow?", lang: en, intent: paint_object, entities: { object: cube_2, colour: yellow } }
- { text: "Bring me a green sphere", lang: en, intent: paint_object, entities: { object: ball, colour: green } }
- { text: "Would you mind painting a block white?", lang: en, intent: paint_object, entities: { object: cube, colour: white } }
- { text: "Make ball 4 gray", lang: en, intent: paint_object, entities: { object: ball_4, colour: grey } }
- { text: "paint a cube", lang: en, intent: paint_object, entities: { object: cube } }
- { text: "a red ball please", lang: en, intent: paint_object, entities: { object: ball, colour: red } }
# glue_object
- { text: "Glue a ball to the left", lang: en, intent: glue_object, entities: { object: ball, direction: left } }
- { text: "Glue the cube on top", lang: en, intent: glue_object, entities: { object: cube, direction: top } }
- { text: "Could you glue ball 2 to the right?", lang: en, intent: glue_object, entities: { object: ball_2, direction: right } }
- { text: "Stick a cube underneath", lang: en, intent: glue_object, entities: { object: cube, direction: bottom } }
- { text: "Glue a sphere below the last piece", lang: en, intent: glue_object, entities: { object: ball, direction: bottom } }
- { text: "I'd like a rectangle glued on the right side", lang: en, intent: glue_object, entities: { object: cube, direction: right } }
- { text: "glue a ball", lang: en, intent: glue_object, entities: { object: ball } }
- { text: "Glue a block up top", lang: en, intent: glue_object, entities: { object: cube, direction: top } }
# screw_object
- { text: "Screw a cube to the right", lang: en, intent: screw_object, entities: { object: cube, direction: right } }
- { text: "Screw a ball on top", lang: en, intent: screw_object, entities: { object: ball, direction: top } }
- { text: "Could you screw cube 4 to the left?", lang: en, intent: screw_object, entities: { object: cube_4, direction: left } }
- { text: "Please screw a sphere beneath it", lang: en, intent: screw_object, entities: { object: ball, direction: bottom } }
- { text: "I want a block screwed on above", lang: en, intent: screw_object, entities: { object: cube, direction: top } }
- { text: "Screw ball 6 onto the left side", lang: en, intent: screw_object, entities: { object: ball_6, direction: left } }
- { text: "scerw a cube down below", lang: en, intent: screw_object, entities: { object: cube, direction: bottom } }
# ship_workpiece
- { text: "Ship the workpiece", lang: en, intent: ship_workpiece, entities: {} }
- { text: "I'm done, send it to the customer", lang: en, intent: ship_workpiece, entities: {} }
- { text: "The structure is finished, please ship it", lang: en, intent: ship_workpiece, entities: {} }
- { text: "Could you take my workpiece to shipping?", lang: en, intent: ship_workpiece, entities: {} }
- { text: "Off to the post with it", lang: en, intent: ship_workpiece, entities: {} }
- { text: "Send my work piece off", lang: en, intent: ship_workpiece, entities: {} }
# out of scope robot commands
- { text: "Sand ball 2", lang: en, intent: none, entities: {} }
- { text: "Drill a hole in cube 3", lang: en, intent: none, entities: {} }
- { text: "Polish the start piece", lang: en, intent: none, entities: {} }
- { text: "Rotate the workpiece by 90 degrees", lang: en, intent: none, entities: {} }
- { text: "Throw a ball to me", lang: en, intent: none, entities: {} }
- { text: "Stack the cubes in the warehouse", lang: en, intent: none, entities: {} }
- { text: "Count the balls on the shelf", lang: en, intent: none, entities: {} }
- { text: "Charge the transporter", lang: en, intent: none, entities: {} }
- { text: "Spin around", lang: en, intent: none, entities: {} }
- { text: "This is the kitchen", lang: en, intent: none, entities: {} }
- { text: "Weld the cube to the ball", lang: en, intent: none, entities: {} }
- { text: "Remove the last piece from my workpiece", lang: en, intent: none, entities: {} }
# small talk
- { text: "Hi there, how's it going?", lang: en, intent: none, entities: {} }
- { text: "Thank you, that looks great", lang: en, intent: none, entities: {} }
- { text: "Is it lunchtime yet?", lang: en, intent: none, entities: {} }
- { text: "You're doing a good job, robot", lang: en, intent: none, entities: {} }
# unknown mentions
- { text: "Bring me a pyramid", lang: en, intent: bring_object, entities: {}, unknown: { object: "pyramid" } }
- { text: "Paint a cube purple", lang: en, intent: paint_object, entities: { object: cube }, unknown: { colour: "purple" } }
- { text: "Glue a cylinder on top", lang: en, intent: glue_object, entities: { direction: top }, unknown: { object: "cylinder" } }
- { text: "Paint the ball orange", lang: en, intent: paint_object, entities: { object: ball }, unknown: { colour: "orange" } }
- { text: "Bring me ball 9", lang: en, intent: bring_object, entities: {}, unknown: { object: "ball 9" } }
- { text: "Screw a cone to the left", lang: en, intent: screw_object, entities: { direction: left }, unknown: { object: "cone" } }
#
# ---------------- Deutsch ----------------
# bring_object
- { text: "Bring mir eine Kugel", lang: de, intent: bring_object, entities: { object: ball } }
- { text: "Würfel bitte", lang: de, intent: bring_object, entities: { object: cube } }
- { text: "Kannst du mir Kugel 5 holen?", lang: de, intent: bring_object, entities: { object: ball_5 } }
- { text: "Ich brauch einen Klotz aus dem Lager", lang: de, intent: bring_object, entities: { object: cube } }
- { text: "Hol mir mal Würfel 1 aus dem Regal", lang: de, intent: bring_object, entities: { object: cube_1 } }
- { text: "Noch einen Ball bitte", lang: de, intent: bring_object, entities: { object: ball } }
- { text: "Könntest du mir einen Quader bringen?", lang: de, intent: bring_object, entities: { object: cube } }
- { text: "Zum Teil bin ich fertig, bring mir noch eine Kugle", lang: de, intent: bring_object, entities: { object: ball } }
- { text: "Eine Kugel soll zu meinem Arbeitsplatz gebracht werden", lang: de, intent: bring_object, entities: { object: ball } }
# paint_object
- { text: "Mal eine Kugel rot an", lang: de, intent: paint_object, entities: { object: ball, colour: red } }
- { text: "Ich brauche einen blauen Würfel", lang: de, intent: paint_object, entities: { object: cube, colour: blue } }
- { text: "Lackier Würfel 3 gelb", lang: de, intent: paint_object, entities: { object: cube_3, colour: yellow } }
- { text: "Könntest du eine Kugel grün lackieren?", lang: de, intent: paint_object, entities: { object: ball, colour: green } }
- { text: "Ein weisser Klotz wäre gut", lang: de, intent: paint_object, entities: { object: cube, colour: white } }
- { text: "Kugel 2 soll grau lackiert werden", lang: de, intent: paint_object, entities: { object: ball_2, colour: grey } }
- { text: "Lackier mir einen Würfel", lang: de, intent: paint_object, entities: { object: cube } }
- { text: "Bring mir eine gelbe Kugel", lang: de, intent: paint_object, entities: { object: ball, colour: yellow } }
# glue_object
- { text: "Kleb eine Kugel links an", lang: de, intent: glue_object, entities: { object: ball, direction: left } }
- { text: "Den Würfel bitte oben ankleben", lang: de, intent: glue_object, entities: { object: cube, direction: top } }
- { text: "Kannst du Kugel 1 rechts ankleben?", lang: de, intent: glue_object, entities: { object: ball_1, direction: right } }
- { text: "Kleb einen Klotz darunter", lang: de, intent: glue_object, entities: { object: cube, direction: bottom } }
- { text: "Eine Kugel soll nach rechts geklebt werden", lang: de, intent: glue_object, entities: { object: ball, direction: right } }
- { text: "Kleb das Rechteck unten dran", lang: de, intent: glue_object, entities: { object: cube, direction: bottom } }
- { text: "Kleb einen Würfel an", lang: de, intent: glue_object, entities: { object: cube } }
# screw_object
- { text: "Schraub einen Würfel rechts an", lang: de, intent: screw_object, entities: { object: cube, direction: right } }
- { text: "Schraub eine Kugel oben drauf", lang: de, intent: screw_object, entities: { object: ball, direction: top } }
- { text: "Würfel 6 bitte links anschrauben", lang: de, intent: screw_object, entities: { object: cube_6, direction: left } }
- { text: "Die Kugel soll unten angeschraubt werden", lang: de, intent: screw_object, entities: { object: ball, direction: bottom } }
- { text: "Kannst du einen Quader nach oben schrauben?", lang: de, intent: screw_object, entities: { object: cube, direction: top } }
- { text: "Schraub Kugel 4 nach links", lang: de, intent: screw_object, entities: { object: ball_4, direction: left } }
- { text: "Eine Kugel anschrauben", lang: de, intent: screw_object, entities: { object: ball } }
- { text: "Schraub einen Block rechts dran", lang: de, intent: screw_object, entities: { object: cube, direction: right } }
# ship_workpiece
- { text: "Versende das Werkstück", lang: de, intent: ship_workpiece, entities: {} }
- { text: "Ich bin fertig, schick es zum Kunden", lang: de, intent: ship_workpiece, entities: {} }
- { text: "Das Werkstück kann zur Post", lang: de, intent: ship_workpiece, entities: {} }
- { text: "Fertig! Ab in den Versand damit", lang: de, intent: ship_workpiece, entities: {} }
- { text: "Das Werkstück soll an den Kunden geschickt werden", lang: de, intent: ship_workpiece, entities: {} }
- { text: "Könntest du mein Werkstück verschicken?", lang: de, intent: ship_workpiece, entities: {} }
# out of scope robot commands
- { text: "Schleif die Kugel ab", lang: de, intent: none, entities: {} }
- { text: "Bohr ein Loch in Würfel 2", lang: de, intent: none, entities: {} }
- { text: "Polier das Anfangsstück", lang: de, intent: none, entities: {} }
- { text: "Dreh das Werkstück um", lang: de, intent: none, entities: {} }
- { text: "Wirf mir eine Kugel zu", lang: de, intent: none, entities: {} }
- { text: "Stapel die Würfel im Lager", lang: de, intent: none, entities: {} }
- { text: "Zähl die Kugeln im Regal", lang: de, intent: none, entities: {} }
- { text: "Lade den Transporter auf", lang: de, intent: none, entities: {} }
- { text: "Dreh dich mal im Kreis", lang: de, intent: none, entities: {} }
- { text: "Das hier ist die Küche", lang: de, intent: none, entities: {} }
- { text: "Nimm das letzte Teil wieder ab", lang: de, intent: none, entities: {} }
- { text: "Häng das Werkstück an die Wand", lang: de, intent: none, entities: {} }
# small talk
- { text: "Hallo, wie läuft's?", lang: de, intent: none, entities: {} }
- { text: "Danke schön!", lang: de, intent: none, entities: {} }
- { text: "Wann ist eigentlich Mittagspause?", lang: de, intent: none, entities: {} }
- { text: "Du bist ein toller Roboter", lang: de, intent: none, entities: {} }
# unknown mentions
- { text: "Bring mir eine Pyramide", lang: de, intent: bring_object, entities: {}, unknown: { object: "Pyramide" } }
- { text: "Mal den Würfel lila an", lang: de, intent: paint_object, entities: { object: cube }, unknown: { colour: "lila" } }
- { text: "Kleb einen Zylinder oben drauf", lang: de, intent: glue_object, entities: { direction: top }, unknown: { object: "Zylinder" } }
- { text: "Lackier die Kugel orange", lang: de, intent: paint_object, entities: { object: ball }, unknown: { colour: "orange" } }
- { text: "Bring mir Würfel 8", lang: de, intent: bring_object, entities: {}, unknown: { object: "Würfel 8" } }
