# tuned: never — written blind on 2026-12-20 from the world description only (KB ids, labels,
# task names and parameters); never used to tune templates or engine.
# --- English: bring_object
- { text: "Could you bring me the EdelGold A+ housing?", lang: en, intent: bring_object, entities: { object: edelgold_a_plus } }
- { text: "I need the Precise Clock A3 at my bench.", lang: en, intent: bring_object, entities: { object: precise_clock_a3 } }
- { text: "brown leather strap, please", lang: en, intent: bring_object, entities: { object: brown_leather_band } }
- { text: "Fetch me a cover glass from storage", lang: en, intent: bring_object, entities: { object: cover_glass } }
- { text: "Bring the long M1 screws here", lang: en, intent: bring_object, entities: { object: screws_m1_5mm } }
- { text: "Can I have a movement, please?", lang: en, intent: bring_object, entities: { object: clockwork } }
- { text: "Bring me the Berger Clasic", lang: en, intent: bring_object, entities: { object: berger_classic } }
# --- English: glue_parts
- { text: "Glue the Crystalclear 45mm onto the EdelGold B+", lang: en, intent: glue_parts, entities: { part: crystalclear_45mm, target: edelgold_b_plus } }
- { text: "Please glue the cover glass onto the housing", lang: en, intent: glue_parts, entities: { part: cover_glass, target: housing } }
- { text: "Could the YuMi glue the B2 clockwork into the gold housing?", lang: en, intent: glue_parts, entities: { part: precise_clock_b2, target: edelgold_b_minus } }
- { text: "I'd like the 40 mm cover glass glued on the EdelGold A plus", lang: en, intent: glue_parts, entities: { part: crystalclear_40mm, target: edelgold_a_plus } }
- { text: "Glue a crystal onto the Edelgold B minus housing", lang: en, intent: glue_parts, entities: { part: cover_glass, target: edelgold_b_minus } }
- { text: "glue the watch glass on", lang: en, intent: glue_parts, entities: { part: cover_glass } }
# --- English: hand_screws
- { text: "Hand me the screws that fit the current workpiece", lang: en, intent: hand_screws, entities: {} }
- { text: "Give me the screws that fit the Berger Classic", lang: en, intent: hand_screws, entities: { target: berger_classic } }
- { text: "I need the right screws for the Precise Clock A3", lang: en, intent: hand_screws, entities: { target: precise_clock_a3 } }
- { text: "screws for this one, please", lang: en, intent: hand_screws, entities: {} }
- { text: "Could you pass me matching screws for the SilverLine C2?", lang: en, intent: hand_screws, entities: { target: silverline_c2 } }
- { text: "Get me the fitting screws for the Swiss Motion S1 movement", lang: en, intent: hand_screws, entities: { target: swiss_motion_s1 } }
# --- English: inspect_object
- { text: "Inspect the EdelGold A+ for scratches", lang: en, intent: inspect_object, entities: { object: edelgold_a_plus, aspect: scratches } }
- { text: "Please check the Crystalclear 45 mm for cracks", lang: en, intent: inspect_object, entities: { object: crystalclear_45mm, aspect: cracks } }
- { text: "Could the Kuka look at the steel band for dents?", lang: en, intent: inspect_object, entities: { object: steel_band, aspect: dents } }
- { text: "Have the Precise Clock B2 checked for dust", lang: en, intent: inspect_object, entities: { object: precise_clock_b2, aspect: dust } }
- { text: "The finished watch needs to be inspected for fingerprints", lang: en, intent: inspect_object, entities: { object: finished_wristwatch, aspect: fingerprints } }
- { text: "inspect the gold housing", lang: en, intent: inspect_object, entities: { object: edelgold_b_minus } }
# --- English: move_object
- { text: "Take the housing from storage to the gluing station", lang: en, intent: move_object, entities: { object: housing, destination: yumi_cell } }
- { text: "Move the glass that is at the Kuka cell to the YuMi cell", lang: en, intent: move_object, entities: { object: cover_glass, destination: yumi_cell } }
- { text: "Please put the steel bracelet on the shipping table", lang: en, intent: move_object, entities: { object: steel_band, destination: shipping } }
- { text: "Transport the Berger Classic back to the warehouse", lang: en, intent: move_object, entities: { object: berger_classic, destination: storage } }
- { text: "Could you carry the B2 clockwork over to the YuMi?", lang: en, intent: move_object, entities: { object: precise_clock_b2, destination: yumi_cell } }
- { text: "Send the short M1 screws to the Kuka cell", lang: en, intent: move_object, entities: { object: screws_m1_3mm, destination: kuka_cell } }
- { text: "Move the movement from my workbench to the inspection station", lang: en, intent: move_object, entities: { object: clockwork, destination: kuka_cell } }
# --- English: ship_object
- { text: "Ship the finished watch", lang: en, intent: ship_object, entities: { object: finished_wristwatch } }
- { text: "Please send the assembled watch to the customer", lang: en, intent: ship_object, entities: { object: finished_wristwatch } }
- { text: "The finished product is ready, ship it", lang: en, intent: ship_object, entities: { object: finished_wristwatch } }
- { text: "ship it", lang: en, intent: ship_object, entities: {} }
- { text: "Send out the finshed watch", lang: en, intent: ship_object, entities: { object: finished_wristwatch } }
# --- English: out-of-scope robot commands
- { text: "Polish the EdelGold A+ housing", lang: en, intent: none, entities: {} }
- { text: "Drill a hole into the Berger Classic", lang: en, intent: none, entities: {} }
- { text: "Sand the edges of the steel band", lang: en, intent: none, entities: {} }
- { text: "Weld the steel band to the silver housing", lang: en, intent: none, entities: {} }
- { text: "Rotate the Precise Clock A3 by 90 degrees", lang: en, intent: none, entities: {} }
- { text: "Throw the black leather strap in the bin", lang: en, intent: none, entities: {} }
- { text: "Count the M1 screws in storage", lang: en, intent: none, entities: {} }
- { text: "Charge the drone", lang: en, intent: none, entities: {} }
- { text: "MiR, spin around", lang: en, intent: none, entities: {} }
- { text: "This is the kitchen", lang: en, intent: none, entities: {} }
- { text: "Hang the finished watch on the wall", lang: en, intent: none, entities: {} }
# --- English: small talk
- { text: "Good morning, how are you?", lang: en, intent: none, entities: {} }
- { text: "Thanks a lot, that's all for now", lang: en, intent: none, entities: {} }
- { text: "What time is the lunch break?", lang: en, intent: none, entities: {} }
- { text: "You robots are doing a great job", lang: en, intent: none, entities: {} }
# --- English: unknown mentions
- { text: "Bring me the titanium housing", lang: en, intent: bring_object, entities: {}, unknown: { object: "titanium housing" } }
- { text: "Move the EdelGold A+ to the paint shop", lang: en, intent: move_object, entities: { object: edelgold_a_plus }, unknown: { destination: "paint shop" } }
- { text: "Glue the Crystalclear 50mm onto the EdelGold B+", lang: en, intent: glue_parts, entities: { target: edelgold_b_plus }, unknown: { part: "Crystalclear 50mm" } }
- { text: "Check the silver housing for rust", lang: en, intent: inspect_object, entities: { object: silverline_c2 }, unknown: { aspect: "rust" } }
- { text: "Ship the Rolex Daytona", lang: en, intent: ship_object, entities: {}, unknown: { object: "Rolex Daytona" } }
# --- German: bring_object
- { text: "Bring mir bitte das Stahlarmband", lang: de, intent: bring_object, entities: { object: steel_band } }
- { text: "Könntest du mir das Uhrwerk A3 holen?", lang: de, intent: bring_object, entities: { object: precise_clock_a3 } }
- { text: "Ich brauche das Goldgehäuse an meinem Arbeitsplatz", lang: de, intent: bring_object, entities: { object: edelgold_b_minus } }
- { text: "Lederarmband schwarz bitte", lang: de, intent: bring_object, entities: { object: black_leather_band } }
- { text: "Hol mir mal ein Deckglas aus dem Lager", lang: de, intent: bring_object, entities: { object: cover_glass } }
- { text: "Die langen M1-Schrauben bitte hierher", lang: de, intent: bring_object, entities: { object: screws_m1_5mm } }
- { text: "Bring mir das Stahlgehäsue", lang: de, intent: bring_object, entities: { object: berger_classic } }
# --- German: glue_parts
- { text: "Klebe das 45-mm-Deckglas auf das EdelGold A+", lang: de, intent: glue_parts, entities: { part: crystalclear_45mm, target: edelgold_a_plus } }
- { text: "Das Deckglas soll auf das Gehäuse geklebt werden", lang: de, intent: glue_parts, entities: { part: cover_glass, target: housing } }
- { text: "Könntest du das Uhrwerk B2 in das Goldgehäuse kleben?", lang: de, intent: glue_parts, entities: { part: precise_clock_b2, target: edelgold_b_minus } }
- { text: "Bitte das Uhrglas auf das EdelGold B plus kleben", lang: de, intent: glue_parts, entities: { part: cover_glass, target: edelgold_b_plus } }
- { text: "Kleb mal das Crystalclear 40mm aufs EdelGold B-", lang: de, intent: glue_parts, entities: { part: crystalclear_40mm, target: edelgold_b_minus } }
- { text: "Die YuMi soll das Precise Clock B2 auf das EdelGold A plus kleben", lang: de, intent: glue_parts, entities: { part: precise_clock_b2, target: edelgold_a_plus } }
# --- German: hand_screws
- { text: "Gib mir die passenden Schrauben für das aktuelle Werkstück", lang: de, intent: hand_screws, entities: {} }
- { text: "Ich brauche die Schrauben, die zum Berger Classic passen", lang: de, intent: hand_screws, entities: { target: berger_classic } }
- { text: "Reich mir bitte die passenden Schrauben für das Uhrwerk S1", lang: de, intent: hand_screws, entities: { target: swiss_motion_s1 } }
- { text: "passende Schrauben bitte", lang: de, intent: hand_screws, entities: {} }
- { text: "Könntest du mir die Schrauben für das Silbergehäuse geben?", lang: de, intent: hand_screws, entities: { target: silverline_c2 } }
- { text: "Für das Precise Clock A3 brauche ich die richtigen Schrauben", lang: de, intent: hand_screws, entities: { target: precise_clock_a3 } }
# --- German: inspect_object
- { text: "Prüfe das EdelGold B+ auf Kratzer", lang: de, intent: inspect_object, entities: { object: edelgold_b_plus, aspect: scratches } }
- { text: "Das Stahlarmband muss auf Dellen geprüft werden", lang: de, intent: inspect_object, entities: { object: steel_band, aspect: dents } }
- { text: "Kannst du das 40-mm-Deckglas auf Risse untersuchen?", lang: de, intent: inspect_object, entities: { object: crystalclear_40mm, aspect: cracks } }
- { text: "Bitte die fertige Uhr auf Fingerabdrücke kontrollieren", lang: de, intent: inspect_object, entities: { object: finished_wristwatch, aspect: fingerprints } }
- { text: "Check mal das Uhrwerk B2 auf Staub", lang: de, intent: inspect_object, entities: { object: precise_clock_b2, aspect: dust } }
- { text: "Inspiziere das Goldgehäuse", lang: de, intent: inspect_object, entities: { object: edelgold_b_minus } }
- { text: "Prüf mal, ob das braune Lederarmband Kratzer hat", lang: de, intent: inspect_object, entities: { object: brown_leather_band, aspect: scratches } }
# --- German: move_object
- { text: "Fahr das EdelGold A+ zur Prüfstation", lang: de, intent: move_object, entities: { object: edelgold_a_plus, destination: kuka_cell } }
- { text: "Das Gehäuse vom Lager zur Klebestation bringen", lang: de, intent: move_object, entities: { object: housing, destination: yumi_cell } }
- { text: "Das Deckglas, das in der Kuka-Zelle liegt, bitte zur YuMi-Zelle bringen", lang: de, intent: move_object, entities: { object: cover_glass, destination: yumi_cell } }
- { text: "Leg das Metallarmband auf den Versandtisch", lang: de, intent: move_object, entities: { object: steel_band, destination: shipping } }
- { text: "Das Berger Classic soll zurück ins Lager gebracht werden", lang: de, intent: move_object, entities: { object: berger_classic, destination: storage } }
- { text: "Transportiere die kurzen M1-Schrauben zur Kuka-Zelle", lang: de, intent: move_object, entities: { object: screws_m1_3mm, destination: kuka_cell } }
- { text: "Könntest du das Uhrwerk von der Werkbank zur Klebestation bringen?", lang: de, intent: move_object, entities: { object: clockwork, destination: yumi_cell } }
# --- German: ship_object
- { text: "Versende die fertige Uhr", lang: de, intent: ship_object, entities: { object: finished_wristwatch } }
- { text: "Die fertige Armbanduhr soll verschickt werden", lang: de, intent: ship_object, entities: { object: finished_wristwatch } }
- { text: "Das fertige Produkt bitte versenden", lang: de, intent: ship_object, entities: { object: finished_wristwatch } }
- { text: "Verschick das", lang: de, intent: ship_object, entities: {} }
- { text: "Kannst du die fertige Uhr an den Kunden schicken?", lang: de, intent: ship_object, entities: { object: finished_wristwatch } }
# --- German: out-of-scope robot commands
- { text: "Polier das EdelGold A+", lang: de, intent: none, entities: {} }
- { text: "Bohr ein Loch in das Stahlgehäuse", lang: de, intent: none, entities: {} }
- { text: "Schleif das Metallarmband ab", lang: de, intent: none, entities: {} }
- { text: "Schweiß das Stahlarmband an das Berger Classic", lang: de, intent: none, entities: {} }
- { text: "Dreh das Uhrwerk A3 um 90 Grad", lang: de, intent: none, entities: {} }
- { text: "Wirf das schwarze Lederarmband weg", lang: de, intent: none, entities: {} }
- { text: "Zähl die Schrauben im Lager", lang: de, intent: none, entities: {} }
- { text: "Lade die Drohne auf", lang: de, intent: none, entities: {} }
- { text: "MiR, dreh dich im Kreis", lang: de, intent: none, entities: {} }
- { text: "Das hier ist die Küche", lang: de, intent: none, entities: {} }
- { text: "Häng die fertige Uhr an die Wand", lang: de, intent: none, entities: {} }
# --- German: small talk
- { text: "Guten Morgen, wie geht's?", lang: de, intent: none, entities: {} }
- { text: "Danke, das war's erstmal", lang: de, intent: none, entities: {} }
- { text: "Wann ist Mittagspause?", lang: de, intent: none, entities: {} }
- { text: "Gut gemacht, ihr Roboter!", lang: de, intent: none, entities: {} }
# --- German: unknown mentions
- { text: "Bring mir das Keramikgehäuse", lang: de, intent: bring_object, entities: {}, unknown: { object: "Keramikgehäuse" } }
- { text: "Bring das Stahlarmband in die Lackiererei", lang: de, intent: move_object, entities: { object: steel_band }, unknown: { destination: "Lackiererei" } }
- { text: "Klebe das Crystalclear 50mm auf das EdelGold A+", lang: de, intent: glue_parts, entities: { target: edelgold_a_plus }, unknown: { part: "Crystalclear 50mm" } }
- { text: "Prüf das Silbergehäuse auf Rost", lang: de, intent: inspect_object, entities: { object: silverline_c2 }, unknown: { aspect: "Rost" } }
- { text: "Versende die Omega Speedmaster", lang: de, intent: ship_object, entities: {}, unknown: { object: "Omega Speedmaster" } }
