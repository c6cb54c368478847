# tuned: against — the engine and templates were revised while looking at these sentences;
# their figures are not a measure of unseen phrasing (see nlu_blind.yaml).
# Held-out NLU evaluation set for the MRK4.0 watch factory (thesis ch. 7, §7.5).
# Written apart from the task templates: other verbs, other sentence shapes, both languages,
# some out-of-domain sentences (intent `none`).
# Format: list of {text, lang, intent, entities: {slot: value}}. Values are KB instance ids or
# list values; deictic references use `@it` (the object last interacted with: "it", "es") and
# `@workpiece` (the worker's current workpiece), which the dialogue grounds (thesis §5.2.5).
# A kind named instead of an instance ("the finished watch") has the concept's snake-case id
# (`finished_wristwatch`), which the dialogue resolves to a fitting instance. A flaw that is no
# value of `inspect_object.aspect` ("damaged", "Schäden") fills no slot (the default applies).
- { text: "Please bring me the EdelGold B-", lang: en, intent: bring_object, entities: { object: edelgold_b_minus } }
- { text: "I need a Precise Clock A3", lang: en, intent: bring_object, entities: { object: precise_clock_a3 } }
- { text: "Supply me with a set of brown leather band.", lang: en, intent: bring_object, entities: { object: brown_leather_band } }
- { text: "Could I have the SilverLine C2 housing over here?", lang: en, intent: bring_object, entities: { object: silverline_c2 } }
- { text: "Fetch the Swiss Motion S1 clockwork for me", lang: en, intent: bring_object, entities: { object: swiss_motion_s1 } }
- { text: "I'm missing a black leather strap, get me one", lang: en, intent: bring_object, entities: { object: black_leather_band } }
- { text: "Deliver a steel bracelet to my place", lang: en, intent: bring_object, entities: { object: steel_band } }
- { text: "A Crystalclear 40mm cover glass would be great", lang: en, intent: bring_object, entities: { object: crystalclear_40mm } }
- { text: "get me the edelgold b plus housing quickly", lang: en, intent: bring_object, entities: { object: edelgold_b_plus } }
- { text: "Bring mir bitte das EdelGold B- Gehäuse", lang: de, intent: bring_object, entities: { object: edelgold_b_minus } }
- { text: "Ich bräuchte noch ein Precise Clock A3 Uhrwerk", lang: de, intent: bring_object, entities: { object: precise_clock_a3 } }
- { text: "Hol mir mal das braune Lederarmband", lang: de, intent: bring_object, entities: { object: brown_leather_band } }
- { text: "Wäre es möglich, mir ein Edelstahlarmband zu liefern?", lang: de, intent: bring_object, entities: { object: steel_band } }
- { text: "Gib mir das SilverLine C2 Gehäuse her", lang: de, intent: bring_object, entities: { object: silverline_c2 } }
- { text: "Ich benötige ein Crystalclear 45mm Deckglas", lang: de, intent: bring_object, entities: { object: crystalclear_45mm } }
- { text: "Move the EdelGold B- housing to the Kuka cell", lang: en, intent: move_object, entities: { object: edelgold_b_minus, destination: kuka_cell } }
- { text: "Take the brown leather band back to the storage shelf", lang: en, intent: move_object, entities: { object: brown_leather_band, destination: storage } }
- { text: "Carry the Precise Clock A3 over to the YuMi station", lang: en, intent: move_object, entities: { object: precise_clock_a3, destination: yumi_cell } }
- { text: "Put it on the shipping table", lang: en, intent: move_object, entities: { object: "@it", destination: shipping } }
- { text: "Relocate the SilverLine C2 to the warehouse", lang: en, intent: move_object, entities: { object: silverline_c2, destination: storage } }
- { text: "I want the steel band moved to my workbench", lang: en, intent: move_object, entities: { object: steel_band, destination: workbench } }
- { text: "Bring das Deckglas Crystalclear 40mm in die YuMi Zelle", lang: de, intent: move_object, entities: { object: crystalclear_40mm, destination: yumi_cell } }
- { text: "Fahr das Swiss Motion S1 Uhrwerk zurück ins Lager", lang: de, intent: move_object, entities: { object: swiss_motion_s1, destination: storage } }
- { text: "Stell das EdelGold B+ Gehäuse auf den Versandtisch", lang: de, intent: move_object, entities: { object: edelgold_b_plus, destination: shipping } }
- { text: "Räum das schwarze Lederband ins Regal", lang: de, intent: move_object, entities: { object: black_leather_band, destination: storage } }
- { text: "Bring es bitte zur Kuka Station", lang: de, intent: move_object, entities: { object: "@it", destination: kuka_cell } }
- { text: "Inspect the EdelGold B- for scratches", lang: en, intent: inspect_object, entities: { object: edelgold_b_minus, aspect: scratches } }
- { text: "Check my current workpiece for dents", lang: en, intent: inspect_object, entities: { object: "@workpiece", aspect: dents } }
- { text: "Have a look at the SilverLine C2 housing, is it damaged?", lang: en, intent: inspect_object, entities: { object: silverline_c2 } }
- { text: "Examine the Crystalclear 45mm cover glass for flaws", lang: en, intent: inspect_object, entities: { object: crystalclear_45mm } }
- { text: "Please verify that the steel bracelet has no scratches", lang: en, intent: inspect_object, entities: { object: steel_band, aspect: scratches } }
- { text: "can you inspect it", lang: en, intent: inspect_object, entities: { object: "@it" } }
- { text: "Prüf das EdelGold B+ Gehäuse auf Kratzer", lang: de, intent: inspect_object, entities: { object: edelgold_b_plus, aspect: scratches } }
- { text: "Untersuche das Precise Clock A3 Uhrwerk auf Schäden", lang: de, intent: inspect_object, entities: { object: precise_clock_a3 } }
- { text: "Kontrollier mal mein aktuelles Werkstück auf Dellen", lang: de, intent: inspect_object, entities: { object: "@workpiece", aspect: dents } }
- { text: "Hat das Stahlarmband irgendwelche Kratzer?", lang: de, intent: inspect_object, entities: { object: steel_band, aspect: scratches } }
- { text: "Send the finished watch to the customer.", lang: en, intent: ship_object, entities: { object: finished_wristwatch } }
- { text: "The assembled watch can go out to the client now", lang: en, intent: ship_object, entities: { object: finished_wristwatch } }
- { text: "Please dispatch the finished wristwatch", lang: en, intent: ship_object, entities: { object: finished_wristwatch } }
- { text: "Ship it to the customer", lang: en, intent: ship_object, entities: { object: "@it" } }
- { text: "Verschick die fertige Uhr an den Kunden", lang: de, intent: ship_object, entities: { object: finished_wristwatch } }
- { text: "Die zusammengebaute Uhr kann jetzt raus zum Kunden", lang: de, intent: ship_object, entities: { object: finished_wristwatch } }
- { text: "Schick es bitte dem Kunden", lang: de, intent: ship_object, entities: { object: "@it" } }
- { text: "Glue a Crystalclear 45mm cover glass to my current workpiece.", lang: en, intent: glue_parts, entities: { part: crystalclear_45mm, target: "@workpiece" } }
- { text: "Glue the Crystalclear 40mm onto the SilverLine C2 housing", lang: en, intent: glue_parts, entities: { part: crystalclear_40mm, target: silverline_c2 } }
- { text: "Stick the 45mm cover glass on the EdelGold B- with adhesive", lang: en, intent: glue_parts, entities: { part: crystalclear_45mm, target: edelgold_b_minus } }
- { text: "Fix the Crystalclear 45mm to it using glue", lang: en, intent: glue_parts, entities: { part: crystalclear_45mm, target: "@it" } }
- { text: "The EdelGold B+ needs the Crystalclear 40mm glued on", lang: en, intent: glue_parts, entities: { part: crystalclear_40mm, target: edelgold_b_plus } }
- { text: "Kleb das Crystalclear 45mm Deckglas auf mein aktuelles Werkstück", lang: de, intent: glue_parts, entities: { part: crystalclear_45mm, target: "@workpiece" } }
- { text: "Verklebe das 40mm Deckglas mit dem SilverLine C2 Gehäuse", lang: de, intent: glue_parts, entities: { part: crystalclear_40mm, target: silverline_c2 } }
- { text: "Das Crystalclear 45mm Uhrglas bitte auf das EdelGold B- Gehäuse kleben", lang: de, intent: glue_parts, entities: { part: crystalclear_45mm, target: edelgold_b_minus } }
- { text: "Hand me the appropriate screws", lang: en, intent: hand_screws, entities: {} }
- { text: "I need the screws that fit the Precise Clock A3", lang: en, intent: hand_screws, entities: { target: precise_clock_a3 } }
- { text: "Give me screws for my current workpiece", lang: en, intent: hand_screws, entities: { target: "@workpiece" } }
- { text: "Which screws do I need for the EdelGold B- housing? Bring them", lang: en, intent: hand_screws, entities: { target: edelgold_b_minus } }
- { text: "Get me the matching screws for it", lang: en, intent: hand_screws, entities: { target: "@it" } }
- { text: "Gib mir die passenden Schrauben", lang: de, intent: hand_screws, entities: {} }
- { text: "Ich brauche Schrauben für das Swiss Motion S1 Uhrwerk", lang: de, intent: hand_screws, entities: { target: swiss_motion_s1 } }
- { text: "Reich mir die richtigen Schrauben für mein Werkstück", lang: de, intent: hand_screws, entities: { target: "@workpiece" } }
- { text: "What time is it?", lang: en, intent: none, entities: {} }
- { text: "How is the weather in Berlin today", lang: en, intent: none, entities: {} }
- { text: "Tell me something about football", lang: en, intent: none, entities: {} }
- { text: "Wie ist das Wetter morgen?", lang: de, intent: none, entities: {} }
- { text: "Wann ist heute Mittagspause?", lang: de, intent: none, entities: {} }
- { text: "Ich habe keine Lust mehr", lang: de, intent: none, entities: {} }
