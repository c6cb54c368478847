# tuned: against — the engine and templates were revised while looking at these sentences;
# their figures are not a measure of unseen phrasing (see nlu_blind.yaml).
# Second held-out set for MRK4.0, written after the template revision of Dec 2026; held out at first,
# looked at since (tuned-against).
# Same format as nlu.yaml.
- { text: "Yo, can you grab me the Berger Classic?", lang: en, intent: bring_object, entities: { object: berger_classic } }
- { text: "I still need the Precise Clock B2 movement", lang: en, intent: bring_object, entities: { object: precise_clock_b2 } }
- { text: "Bring a black leather strap over, please", lang: en, intent: bring_object, entities: { object: black_leather_band } }
- { text: "Could you get the EdelGold A+ housing to me", lang: en, intent: bring_object, entities: { object: edelgold_a_plus } }
- { text: "I require the M1 screws 5 mm", lang: en, intent: bring_object, entities: { object: screws_m1_5mm } }
- { text: "Bitte hol das Berger Classic Gehäuse", lang: de, intent: bring_object, entities: { object: berger_classic } }
- { text: "Kannst du mir das Uhrwerk B2 bringen?", lang: de, intent: bring_object, entities: { object: precise_clock_b2 } }
- { text: "Ich hätte gern das schwarze Lederarmband", lang: de, intent: bring_object, entities: { object: black_leather_band } }
- { text: "Move the Berger Classic to the gluing station", lang: en, intent: move_object, entities: { object: berger_classic, destination: yumi_cell } }
- { text: "Please take the Swiss Motion S1 to the inspection station", lang: en, intent: move_object, entities: { object: swiss_motion_s1, destination: kuka_cell } }
- { text: "The 40 mm cover glass should go back to storage", lang: en, intent: move_object, entities: { object: crystalclear_40mm, destination: storage } }
- { text: "Transport the EdelGold A+ to the shipping station", lang: en, intent: move_object, entities: { object: edelgold_a_plus, destination: shipping } }
- { text: "Bring das Metallarmband zur Prüfstation", lang: de, intent: move_object, entities: { object: steel_band, destination: kuka_cell } }
- { text: "Stell das Uhrwerk A3 an die Klebestation", lang: de, intent: move_object, entities: { object: precise_clock_a3, destination: yumi_cell } }
- { text: "Das Silbergehäuse muss ins Lager", lang: de, intent: move_object, entities: { object: silverline_c2, destination: storage } }
- { text: "Check the Berger Classic for cracks", lang: en, intent: inspect_object, entities: { object: berger_classic, aspect: cracks } }
- { text: "Is there any dust on the Crystalclear 40mm?", lang: en, intent: inspect_object, entities: { object: crystalclear_40mm, aspect: dust } }
- { text: "Inspect the gold housing please", lang: en, intent: inspect_object, entities: { object: edelgold_b_minus } }
- { text: "Look for fingerprints on the Crystalclear 45mm", lang: en, intent: inspect_object, entities: { object: crystalclear_45mm, aspect: fingerprints } }
- { text: "Prüfe das Goldgehäuse auf Fingerabdrücke", lang: de, intent: inspect_object, entities: { object: edelgold_b_minus, aspect: fingerprints } }
- { text: "Kontrolliere bitte das Uhrwerk B2", lang: de, intent: inspect_object, entities: { object: precise_clock_b2 } }
- { text: "Sind Risse im Deckglas Crystalclear 45mm?", lang: de, intent: inspect_object, entities: { object: crystalclear_45mm, aspect: cracks } }
- { text: "Ship the finished product", lang: en, intent: ship_object, entities: { object: finished_wristwatch } }
- { text: "Send the assembled watch off to the customer please", lang: en, intent: ship_object, entities: { object: finished_wristwatch } }
- { text: "Versende bitte die fertige Armbanduhr", lang: de, intent: ship_object, entities: { object: finished_wristwatch } }
- { text: "Das fertige Produkt an den Kunden schicken", lang: de, intent: ship_object, entities: { object: finished_wristwatch } }
- { text: "Glue the Crystalclear 40mm to the EdelGold A+", lang: en, intent: glue_parts, entities: { part: crystalclear_40mm, target: edelgold_a_plus } }
- { text: "Attach the 45 mm cover glass onto my current workpiece with glue", lang: en, intent: glue_parts, entities: { part: crystalclear_45mm, target: "@workpiece" } }
- { text: "Kleb das 40-mm-Deckglas auf das Silbergehäuse", lang: de, intent: glue_parts, entities: { part: crystalclear_40mm, target: silverline_c2 } }
- { text: "Klebe das Uhrwerk B2 in das EdelGold A+", lang: de, intent: glue_parts, entities: { part: precise_clock_b2, target: edelgold_a_plus } }
- { text: "What screws do I need for the Berger Classic?", lang: en, intent: hand_screws, entities: { target: berger_classic } }
- { text: "Hand me the fitting screws for the Swiss Motion S1", lang: en, intent: hand_screws, entities: { target: swiss_motion_s1 } }
- { text: "Bring me the right screws please", lang: en, intent: hand_screws, entities: {} }
- { text: "Welche Schrauben passen zum Berger Classic?", lang: de, intent: hand_screws, entities: { target: berger_classic } }
- { text: "Ich brauche die passenden Schrauben", lang: de, intent: hand_screws, entities: {} }
- { text: "Who won the match yesterday?", lang: en, intent: none, entities: {} }
- { text: "Play some music", lang: en, intent: none, entities: {} }
- { text: "Wo ist die Kantine?", lang: de, intent: none, entities: {} }
- { text: "Mir ist langweilig", lang: de, intent: none, entities: {} }
