# tuned: against — written blind on 2026-12-20 from the world description only (KB ids, labels,
# task names and parameters); its misses were looked at on 2026-12-20 to improve the engine, so it is
# tuned-against now (nlu_blind2.yaml is the never-tuned set written the same way).
#
# ---------------- English ----------------
# bring_object
- { text: "Could you fetch me the EdelGold A+ housing?", lang: en, intent: bring_object, entities: { object: edelgold_a_plus } }
- { text: "I need the Precise Clock A3 at my bench", lang: en, intent: bring_object, entities: { object: precise_clock_a3 } }
- { text: "steel bracelet, please", lang: en, intent: bring_object, entities: { object: steel_band } }
- { text: "Bring me the brown leather strap", lang: en, intent: bring_object, entities: { object: brown_leather_band } }
- { text: "Would you mind getting me the short M1 screws?", lang: en, intent: bring_object, entities: { object: screws_m1_3mm } }
- { text: "In case you have a minute, bring the 45 mm cover glass here", lang: en, intent: bring_object, entities: { object: crystalclear_45mm } }
- { text: "Bring me a watch movement", lang: en, intent: bring_object, entities: { object: clockwork } }
- { text: "get me the silverline c2", lang: en, intent: bring_object, entities: { object: silverline_c2 } }
- { text: "Can I have the Berger Clasic please", lang: en, intent: bring_object, entities: { object: berger_classic } }
- { text: "I'd like an Edelmeier housing on my workbench", lang: en, intent: bring_object, entities: { object: edelmeier_housing } }
# move_object
- { text: "Move the Berger Classic to the inspection station", lang: en, intent: move_object, entities: { object: berger_classic, destination: kuka_cell } }
- { text: "Take the EdelGold B minus from storage to the gluing station", lang: en, intent: move_object, entities: { object: edelgold_b_minus, destination: yumi_cell } }
- { text: "Please put the Crystalclear 40mm that is at the Kuka cell back into storage", lang: en, intent: move_object, entities: { object: crystalclear_40mm, destination: storage } }
- { text: "The Swiss Motion S1 needs to go to the YuMi cell", lang: en, intent: move_object, entities: { object: swiss_motion_s1, destination: yumi_cell } }
- { text: "Send the black leather band over to the Kuka cell", lang: en, intent: move_object, entities: { object: black_leather_band, destination: kuka_cell } }
- { text: "Could the long M1 screws be taken back to stock?", lang: en, intent: move_object, entities: { object: screws_m1_5mm, destination: storage } }
- { text: "Move the steel housing to the shipping table", lang: en, intent: move_object, entities: { object: berger_classic, destination: shipping } }
- { text: "B2 clockwork to the gluing station", lang: en, intent: move_object, entities: { object: precise_clock_b2, destination: yumi_cell } }
# inspect_object
- { text: "Inspect the EdelGold A plus for scratches", lang: en, intent: inspect_object, entities: { object: edelgold_a_plus, aspect: scratches } }
- { text: "Check the Crystalclear 40 mm for cracks", lang: en, intent: inspect_object, entities: { object: crystalclear_40mm, aspect: cracks } }
- { text: "Could you have a look whether the silver housing has any dents?", lang: en, intent: inspect_object, entities: { object: silverline_c2, aspect: dents } }
- { text: "Is there dust on the 45 mm cover glass? Please check it", lang: en, intent: inspect_object, entities: { object: crystalclear_45mm, aspect: dust } }
- { text: "inspect the steel band", lang: en, intent: inspect_object, entities: { object: steel_band } }
- { text: "I need the gold housing checked for fingerprints", lang: en, intent: inspect_object, entities: { object: edelgold_b_minus, aspect: fingerprints } }
- { text: "Have the Kuka take a look at the Precise Clock B 2", lang: en, intent: inspect_object, entities: { object: precise_clock_b2 } }
# glue_parts
- { text: "Glue the Crystalclear 45mm onto the EdelGold A+", lang: en, intent: glue_parts, entities: { part: crystalclear_45mm, target: edelgold_a_plus } }
- { text: "Please glue the cover glass onto the housing", lang: en, intent: glue_parts, entities: { part: cover_glass, target: housing } }
- { text: "Could the YuMi glue the 40 mm cover glass on the EdelGold B plus housing?", lang: en, intent: glue_parts, entities: { part: crystalclear_40mm, target: edelgold_b_plus } }
- { text: "I need the B2 clockwork glued into the gold housing", lang: en, intent: glue_parts, entities: { part: precise_clock_b2, target: edelgold_b_minus } }
- { text: "Stick the Crystalclear 40 millimetre on the Edelgold B minus", lang: en, intent: glue_parts, entities: { part: crystalclear_40mm, target: edelgold_b_minus } }
- { text: "glue a watch glass to the Precise Clock B2", lang: en, intent: glue_parts, entities: { part: cover_glass, target: precise_clock_b2 } }
# hand_screws
- { text: "Hand me the screws that fit the Berger Classic", lang: en, intent: hand_screws, entities: { target: berger_classic } }
- { text: "Give me the screws that fit my current workpiece", lang: en, intent: hand_screws, entities: {} }
- { text: "I need matching screws for the SilverLine C2", lang: en, intent: hand_screws, entities: { target: silverline_c2 } }
- { text: "screws for the Swiss Motion S1, please", lang: en, intent: hand_screws, entities: { target: swiss_motion_s1 } }
- { text: "Could you pass me the right screws?", lang: en, intent: hand_screws, entities: {} }
- { text: "Which screws go with the A3 clockwork? Hand them over", lang: en, intent: hand_screws, entities: { target: precise_clock_a3 } }
# ship_object
- { text: "Ship the finished watch", lang: en, intent: ship_object, entities: { object: finished_wristwatch } }
- { text: "The assembled watch is ready, please send it off to the customer", lang: en, intent: ship_object, entities: { object: finished_wristwatch } }
- { text: "Could you ship the finished product?", lang: en, intent: ship_object, entities: { object: finished_wristwatch } }
- { text: "Get the finished wristwatch shipped", lang: en, intent: ship_object, entities: { object: finished_wristwatch } }
- { text: "The watch is done, dispatch it", lang: en, intent: ship_object, entities: { object: finished_wristwatch } }
# out of scope robot commands
- { text: "Polish the EdelGold A+", lang: en, intent: none, entities: {} }
- { text: "Drill a hole into the Berger Classic", lang: en, intent: none, entities: {} }
- { text: "Sand the edges of the steel band", lang: en, intent: none, entities: {} }
- { text: "Weld the steel band to the SilverLine C2", lang: en, intent: none, entities: {} }
- { text: "Rotate the YuMi by ninety degrees", lang: en, intent: none, entities: {} }
- { text: "Throw the brown leather band in the bin", lang: en, intent: none, entities: {} }
- { text: "Stack all the housings in storage", lang: en, intent: none, entities: {} }
- { text: "Count the M1 screws 5 mm in storage", lang: en, intent: none, entities: {} }
- { text: "Charge the drone", lang: en, intent: none, entities: {} }
- { text: "Spin around", lang: en, intent: none, entities: {} }
- { text: "This is the kitchen", lang: en, intent: none, entities: {} }
- { text: "Wipe the fingerprints off the 40 mm cover glass", lang: en, intent: none, entities: {} }
# small talk
- { text: "Good morning, how are you today?", lang: en, intent: none, entities: {} }
- { text: "Thanks a lot, that was quick!", lang: en, intent: none, entities: {} }
- { text: "What's the weather like outside?", lang: en, intent: none, entities: {} }
- { text: "Tell me a joke", lang: en, intent: none, entities: {} }
# unknown mentions
- { text: "Bring me the titanium housing", lang: en, intent: bring_object, entities: {}, unknown: { object: "titanium housing" } }
- { text: "Move the steel band to the paint shop", lang: en, intent: move_object, entities: { object: steel_band }, unknown: { destination: "paint shop" } }
- { text: "Glue the sapphire glass onto the EdelGold A+", lang: en, intent: glue_parts, entities: { target: edelgold_a_plus }, unknown: { part: "sapphire glass" } }
- { text: "Inspect the Precise Clock C7 for dust", lang: en, intent: inspect_object, entities: { aspect: dust }, unknown: { object: "Precise Clock C7" } }
- { text: "Could you fetch the rubber strap?", lang: en, intent: bring_object, entities: {}, unknown: { object: "rubber strap" } }
- { text: "Take the EdelGold B+ to the canteen", lang: en, intent: move_object, entities: { object: edelgold_b_plus }, unknown: { destination: "canteen" } }
#
# ---------------- Deutsch ----------------
# bring_object
- { text: "Bring mir bitte das EdelGold B+", lang: de, intent: bring_object, entities: { object: edelgold_b_plus } }
- { text: "Stahlarmband bitte", lang: de, intent: bring_object, entities: { object: steel_band } }
- { text: "Könntest du mir das Uhrwerk A3 holen?", lang: de, intent: bring_object, entities: { object: precise_clock_a3 } }
- { text: "Ich brauche das schwarze Lederarmband hier an meinem Arbeitsplatz", lang: de, intent: bring_object, entities: { object: black_leather_band } }
- { text: "Hol mir mal die langen M1-Schrauben", lang: de, intent: bring_object, entities: { object: screws_m1_5mm } }
- { text: "Das Silbergehäuse brauch ich jetzt", lang: de, intent: bring_object, entities: { object: silverline_c2 } }
- { text: "Bringst du mir ein Deckglas?", lang: de, intent: bring_object, entities: { object: cover_glass } }
- { text: "Wäre nett, wenn mir jemand das Crystalclear 40 Millimeter bringen könnte", lang: de, intent: bring_object, entities: { object: crystalclear_40mm } }
- { text: "Gib mir mal ein Berger-Gehäuse", lang: de, intent: bring_object, entities: { object: berger_housing } }
- { text: "Das braune Lederband zu mir bitte", lang: de, intent: bring_object, entities: { object: brown_leather_band } }
# move_object
- { text: "Bring das Berger Classic zur Prüfstation", lang: de, intent: move_object, entities: { object: berger_classic, destination: kuka_cell } }
- { text: "Das Uhrwerk B2 soll vom Lager zur Klebestation gebracht werden", lang: de, intent: move_object, entities: { object: precise_clock_b2, destination: yumi_cell } }
- { text: "Stell das Metallarmband auf den Versandtisch", lang: de, intent: move_object, entities: { object: steel_band, destination: shipping } }
- { text: "Kannst du das 45-mm-Deckglas in die YuMi-Zelle bringen?", lang: de, intent: move_object, entities: { object: crystalclear_45mm, destination: yumi_cell } }
- { text: "Das Goldgehäuse, das in der Kuka-Zelle liegt, bitte zurück ins Lager", lang: de, intent: move_object, entities: { object: edelgold_b_minus, destination: storage } }
- { text: "Die Berger-Schrauben müssen zurück ins Lagerregal", lang: de, intent: move_object, entities: { object: screws_m1_2_3mm, destination: storage } }
- { text: "Transportier das EdelGold A plus zur Kuka-Zelle", lang: de, intent: move_object, entities: { object: edelgold_a_plus, destination: kuka_cell } }
# inspect_object
- { text: "Prüf das EdelGold B- auf Kratzer", lang: de, intent: inspect_object, entities: { object: edelgold_b_minus, aspect: scratches } }
- { text: "Das Stahlgehäuse muss auf Dellen geprüft werden", lang: de, intent: inspect_object, entities: { object: berger_classic, aspect: dents } }
- { text: "Könntest du das 40-mm-Deckglas auf Risse untersuchen?", lang: de, intent: inspect_object, entities: { object: crystalclear_40mm, aspect: cracks } }
- { text: "Schau mal nach, ob auf dem Uhrwerk S1 Staub ist", lang: de, intent: inspect_object, entities: { object: swiss_motion_s1, aspect: dust } }
- { text: "Bitte das SilverLine C2 auf Fingerabdrücke kontrollieren", lang: de, intent: inspect_object, entities: { object: silverline_c2, aspect: fingerprints } }
- { text: "Inspizier das braune Lederarmbnad", lang: de, intent: inspect_object, entities: { object: brown_leather_band } }
- { text: "Das Precise Clock A 3 sollte mal geprüft werden", lang: de, intent: inspect_object, entities: { object: precise_clock_a3 } }
# glue_parts
- { text: "Kleb das Crystalclear 45mm auf das EdelGold A+", lang: de, intent: glue_parts, entities: { part: crystalclear_45mm, target: edelgold_a_plus } }
- { text: "Das Deckglas soll auf das Gehäuse geklebt werden", lang: de, intent: glue_parts, entities: { part: cover_glass, target: housing } }
- { text: "Könnte die YuMi das 40-mm-Deckglas auf das EdelGold B plus kleben?", lang: de, intent: glue_parts, entities: { part: crystalclear_40mm, target: edelgold_b_plus } }
- { text: "Uhrwerk B2 ins Goldgehäuse einkleben, bitte", lang: de, intent: glue_parts, entities: { part: precise_clock_b2, target: edelgold_b_minus } }
- { text: "Ich brauche das Uhrglas auf dem Uhrwerk B2 verklebt", lang: de, intent: glue_parts, entities: { part: cover_glass, target: precise_clock_b2 } }
- { text: "Kleb mal das Cristalclear 40 Millimeter aufs EdelGold B-", lang: de, intent: glue_parts, entities: { part: crystalclear_40mm, target: edelgold_b_minus } }
# hand_screws
- { text: "Gib mir die passenden Schrauben für das Berger Classic", lang: de, intent: hand_screws, entities: { target: berger_classic } }
- { text: "Reich mir bitte die passenden Schrauben", lang: de, intent: hand_screws, entities: {} }
- { text: "Ich brauche Schrauben, die zum Uhrwerk A3 passen", lang: de, intent: hand_screws, entities: { target: precise_clock_a3 } }
- { text: "Schrauben fürs Silbergehäuse bitte", lang: de, intent: hand_screws, entities: { target: silverline_c2 } }
- { text: "Kannst du mir die Schrauben geben, die zu meinem Werkstück passen?", lang: de, intent: hand_screws, entities: {} }
- { text: "Welche Schrauben passen zum EdelGold A+? Gib sie mir bitte", lang: de, intent: hand_screws, entities: { target: edelgold_a_plus } }
# ship_object
- { text: "Versende die fertige Uhr", lang: de, intent: ship_object, entities: { object: finished_wristwatch } }
- { text: "Die fertige Armbanduhr soll verschickt werden", lang: de, intent: ship_object, entities: { object: finished_wristwatch } }
- { text: "Das fertige Produkt kann jetzt in den Versand", lang: de, intent: ship_object, entities: { object: finished_wristwatch } }
- { text: "Die Uhr ist fertig, schick sie raus", lang: de, intent: ship_object, entities: { object: finished_wristwatch } }
- { text: "Könntest du die fertige Uhr versenden?", lang: de, intent: ship_object, entities: { object: finished_wristwatch } }
# out of scope robot commands
- { text: "Polier das Goldgehäuse", lang: de, intent: none, entities: {} }
- { text: "Bohr ein Loch in das Stahlgehäuse", lang: de, intent: none, entities: {} }
- { text: "Schleif das Metallarmband ab", lang: de, intent: none, entities: {} }
- { text: "Schweiß das Stahlarmband an das Berger Classic", lang: de, intent: none, entities: {} }
- { text: "Dreh die YuMi um neunzig Grad", lang: de, intent: none, entities: {} }
- { text: "Wirf das schwarze Lederarmband weg", lang: de, intent: none, entities: {} }
- { text: "Stapel die Gehäuse im Lager", lang: de, intent: none, entities: {} }
- { text: "Zähl die kurzen M1-Schrauben", lang: de, intent: none, entities: {} }
- { text: "Lade die Drohne auf", lang: de, intent: none, entities: {} }
- { text: "Dreh dich mal im Kreis", lang: de, intent: none, entities: {} }
- { text: "Das hier ist die Küche", lang: de, intent: none, entities: {} }
- { text: "Häng das braune Lederarmband an den Haken", lang: de, intent: none, entities: {} }
# small talk
- { text: "Guten Morgen, wie geht's dir?", lang: de, intent: none, entities: {} }
- { text: "Danke, super gemacht!", lang: de, intent: none, entities: {} }
- { text: "Wie wird das Wetter morgen?", lang: de, intent: none, entities: {} }
- { text: "Erzähl mal einen Witz", lang: de, intent: none, entities: {} }
# unknown mentions
- { text: "Bring mir das Keramikgehäuse", lang: de, intent: bring_object, entities: {}, unknown: { object: "Keramikgehäuse" } }
- { text: "Bring das Stahlarmband in die Kantine", lang: de, intent: move_object, entities: { object: steel_band }, unknown: { destination: "Kantine" } }
- { text: "Kleb das Saphirglas auf das EdelGold B+", lang: de, intent: glue_parts, entities: { target: edelgold_b_plus }, unknown: { part: "Saphirglas" } }
- { text: "Prüf das Titanarmband auf Kratzer", lang: de, intent: inspect_object, entities: { aspect: scratches }, unknown: { object: "Titanarmband" } }
- { text: "Ich brauch das Uhrwerk Swiss Motion S5", lang: de, intent: bring_object, entities: {}, unknown: { object: "Swiss Motion S5" } }
