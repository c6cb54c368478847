# tuned: never — written blind on 2026-12-20 from the world description only (KB ids, labels,
# task names and parameters); never used to tune templates or engine.
# ---------------- English ----------------
# bring_object
- { text: "bring me the remtoe", lang: en, intent: bring_object, entities: { object: remote_control } }
- { text: "Could you fetch my reading glasses, please?", lang: en, intent: bring_object, entities: { object: reading_glasses } }
- { text: "Could I have the orange juice from the fridge?", lang: en, intent: bring_object, entities: { object: orange_juice } }
- { text: "tissues please", lang: en, intent: bring_object, entities: { object: tissue_box } }
- { text: "Would you mind getting me a mug?", lang: en, intent: bring_object, entities: { object: mug } }
- { text: "I need the charging cable", lang: en, intent: bring_object, entities: { object: phone_charger } }
- { text: "I'm cold, get me the throw from the couch", lang: en, intent: bring_object, entities: { object: blanket } }
- { text: "fetch me something to drink", lang: en, intent: bring_object, entities: { object: drink } }
# take_object
- { text: "Take grandpa his heart pills", lang: en, intent: take_object, entities: { object: grandpa_pills, person: grandpa } }
- { text: "Please bring today's paper to granddad", lang: en, intent: take_object, entities: { object: newspaper, person: grandpa } }
- { text: "could you take Anna's teddy to my daughter", lang: en, intent: take_object, entities: { object: teddy_bear, person: anna } }
- { text: "give the car keys to dad", lang: en, intent: take_object, entities: { object: car_keys, person: papa } }
- { text: "Julia needs the laptop charger, take it to her", lang: en, intent: take_object, entities: { object: laptop_charger, person: mama } }
# put_object
- { text: "Put the milk back in the fridge", lang: en, intent: put_object, entities: { object: milk, destination: fridge } }
- { text: "the blue cup from the dining table into the dishwasher, please", lang: en, intent: put_object, entities: { object: blue_cup, destination: dishwasher } }
- { text: "carry the blanket into the bedroom", lang: en, intent: put_object, entities: { object: blanket, destination: bedroom } }
- { text: "place the wine glass that's on the sideboard in the sink", lang: en, intent: put_object, entities: { object: wine_glass, destination: kitchen_sink } }
# find_object
- { text: "Where are my car keys?", lang: en, intent: find_object, entities: { object: car_keys } }
- { text: "have you seen my glasses anywhere?", lang: en, intent: find_object, entities: { object: reading_glasses } }
- { text: "find the TV guide", lang: en, intent: find_object, entities: { object: magazine } }
# go_to
- { text: "Robi, go to the kitchen", lang: en, intent: go_to, entities: { destination: kitchen } }
- { text: "Kiwi, drive over to the garage please", lang: en, intent: go_to, entities: { destination: garage } }
- { text: "go back to your docking station", lang: en, intent: go_to, entities: { destination: charging_station } }
- { text: "go and wait under the hall light", lang: en, intent: go_to, entities: { destination: hallway_light } }
# inspect_object
- { text: "Is the red cup clean?", lang: en, intent: inspect_object, entities: { object: red_cup, aspect: clean } }
- { text: "check if the water bottle is empty", lang: en, intent: inspect_object, entities: { object: water_bottle, aspect: empty } }
- { text: "Could you see whether the iPad is charged?", lang: en, intent: inspect_object, entities: { object: tablet, aspect: charged } }
- { text: "have a look if grandma's teacup is cracked", lang: en, intent: inspect_object, entities: { object: tea_cup, aspect: broken } }
- { text: "check the wine glass", lang: en, intent: inspect_object, entities: { object: wine_glass } }
# open_object
- { text: "Open the fridge", lang: en, intent: open_object, entities: { object: fridge_door } }
- { text: "could you open the kitchen window a bit, it's stuffy in here", lang: en, intent: open_object, entities: { object: kitchen_window } }
- { text: "open the dishwasher", lang: en, intent: open_object, entities: { object: dishwasher_machine } }
- { text: "open the garage door for dad", lang: en, intent: open_object, entities: { object: garage_door } }
# close_object
- { text: "close the front door", lang: en, intent: close_object, entities: { object: front_door } }
- { text: "Please shut the bathroom window", lang: en, intent: close_object, entities: { object: bathroom_window } }
- { text: "pull the kitchen blinds down", lang: en, intent: close_object, entities: { object: kitchen_blinds } }
# switch_on
- { text: "turn on the telly", lang: en, intent: switch_on, entities: { device: tv } }
- { text: "switch the kettle on", lang: en, intent: switch_on, entities: { device: kettle } }
- { text: "Could you put the light on in the kitchen?", lang: en, intent: switch_on, entities: { device: kitchen_light } }
- { text: "it's freezing, turn the heating on", lang: en, intent: switch_on, entities: { device: heating } }
# switch_off
- { text: "Switch off the bedside lamp", lang: en, intent: switch_off, entities: { device: bedside_lamp } }
- { text: "turn the radio off", lang: en, intent: switch_off, entities: { device: kitchen_radio } }
- { text: "garage light off", lang: en, intent: switch_off, entities: { device: garage_light } }
# follow_person
- { text: "follow grandma", lang: en, intent: follow_person, entities: { person: grandma } }
- { text: "Kiwi, follow Ben around", lang: en, intent: follow_person, entities: { person: ben } }
- { text: "follow me", lang: en, intent: follow_person, entities: {} }
# out-of-scope robot commands
- { text: "Polish the wine glass", lang: en, intent: none, entities: {} }
- { text: "throw the ball to Ben", lang: en, intent: none, entities: {} }
- { text: "stack the dinner plates", lang: en, intent: none, entities: {} }
- { text: "count the spoons in the cutlery drawer", lang: en, intent: none, entities: {} }
- { text: "charge my phone", lang: en, intent: none, entities: {} }
- { text: "vacuum the living room", lang: en, intent: none, entities: {} }
- { text: "cut the bread with the bread knife", lang: en, intent: none, entities: {} }
- { text: "spin around", lang: en, intent: none, entities: {} }
- { text: "this is the kitchen", lang: en, intent: none, entities: {} }
- { text: "water the plants on the balcony", lang: en, intent: none, entities: {} }
# small talk
- { text: "thanks Robi, you're a star", lang: en, intent: none, entities: {} }
- { text: "good morning!", lang: en, intent: none, entities: {} }
- { text: "how are you today?", lang: en, intent: none, entities: {} }
- { text: "tell me a joke", lang: en, intent: none, entities: {} }
# unknown mentions
- { text: "bring me the green cup", lang: en, intent: bring_object, entities: {}, unknown: { object: "green cup" } }
- { text: "go down to the basement", lang: en, intent: go_to, entities: {}, unknown: { destination: "basement" } }
- { text: "turn on the toaster", lang: en, intent: switch_on, entities: {}, unknown: { device: "toaster" } }
- { text: "take the parcel to uncle Tom", lang: en, intent: take_object, entities: { object: parcel }, unknown: { person: "uncle Tom" } }
- { text: "where's my passport?", lang: en, intent: find_object, entities: {}, unknown: { object: "passport" } }
# ---------------- Deutsch ----------------
# bring_object
- { text: "Bring mir bitte die Zeitung", lang: de, intent: bring_object, entities: { object: newspaper } }
- { text: "Kannst du mir mal meine Brille holen?", lang: de, intent: bring_object, entities: { object: reading_glasses } }
- { text: "Hol mir die Milch aus dem Kühlschrank", lang: de, intent: bring_object, entities: { object: milk } }
- { text: "Ich bräuchte ein Glas", lang: de, intent: bring_object, entities: { object: drinking_glass } }
- { text: "Taschentücher bitte", lang: de, intent: bring_object, entities: { object: tissue_box } }
- { text: "Könntest du mir die Fernbedinung bringen?", lang: de, intent: bring_object, entities: { object: remote_control } }
- { text: "Mir ist kalt, bring mir die Kuscheldecke vom Sofa", lang: de, intent: bring_object, entities: { object: blanket } }
- { text: "Hol mir mal ein Stück Obst", lang: de, intent: bring_object, entities: { object: fruit } }
# take_object
- { text: "Bring Opa seine Tabletten", lang: de, intent: take_object, entities: { object: grandpa_pills, person: grandpa } }
- { text: "Die Zeitung soll zu Opa gebracht werden", lang: de, intent: take_object, entities: { object: newspaper, person: grandpa } }
- { text: "Kannst du Mama den Laptop bringen?", lang: de, intent: take_object, entities: { object: laptop, person: mama } }
- { text: "Bring meiner Tochter ihren Teddy", lang: de, intent: take_object, entities: { object: teddy_bear, person: anna } }
# put_object
- { text: "Stell die Butter zurück in den Kühlschrank", lang: de, intent: put_object, entities: { object: butter, destination: fridge } }
- { text: "Die Müslischale muss in die Spülmaschine", lang: de, intent: put_object, entities: { object: cereal_bowl, destination: dishwasher } }
- { text: "Den Wäschekorb bitte ins Bad bringen", lang: de, intent: put_object, entities: { object: laundry_basket, destination: bathroom } }
- { text: "Kannst du das Weinglas, das auf der Anrichte steht, in die Spüle stellen?", lang: de, intent: put_object, entities: { object: wine_glass, destination: kitchen_sink } }
- { text: "Schirm in den Schuhschrank", lang: de, intent: put_object, entities: { object: umbrella, destination: shoe_cabinet } }
# find_object
- { text: "Wo ist mein Handy?", lang: de, intent: find_object, entities: { object: smartphone } }
- { text: "Wo sind die Autoschlüssel?", lang: de, intent: find_object, entities: { object: car_keys } }
- { text: "Such mal den Akkuschrauber", lang: de, intent: find_object, entities: { object: cordless_drill } }
# go_to
- { text: "Robi, fahr ins Wohnzimmer", lang: de, intent: go_to, entities: { destination: living_room } }
- { text: "Kiwi, ab in die Küche", lang: de, intent: go_to, entities: { destination: kitchen } }
- { text: "Fahr zurück zur Ladestation", lang: de, intent: go_to, entities: { destination: charging_station } }
- { text: "Kiwi soll ins Kinderzimmer fahren", lang: de, intent: go_to, entities: { destination: kids_room } }
- { text: "Stell dich unter die Flurlampe", lang: de, intent: go_to, entities: { destination: hallway_light } }
# inspect_object
- { text: "Ist die blaue Tasse sauber?", lang: de, intent: inspect_object, entities: { object: blue_cup, aspect: clean } }
- { text: "Schau mal nach, ob Annas Handy geladen ist", lang: de, intent: inspect_object, entities: { object: anna_phone, aspect: charged } }
- { text: "Prüf bitte, ob die Thermoskanne leer ist", lang: de, intent: inspect_object, entities: { object: thermos_flask, aspect: empty } }
- { text: "Kannst du nachsehen, ob das Weinglas gesprungen ist?", lang: de, intent: inspect_object, entities: { object: wine_glass, aspect: broken } }
- { text: "Die Müslischale soll kontrolliert werden", lang: de, intent: inspect_object, entities: { object: cereal_bowl } }
# open_object
- { text: "Mach mal den Kühlschrank auf", lang: de, intent: open_object, entities: { object: fridge_door } }
- { text: "Kannst du die Vorhänge aufmachen?", lang: de, intent: open_object, entities: { object: living_room_curtains } }
- { text: "Die Balkontür soll aufgemacht werden", lang: de, intent: open_object, entities: { object: balcony_door } }
- { text: "Spülmaschine auf", lang: de, intent: open_object, entities: { object: dishwasher_machine } }
# close_object
- { text: "Mach die Haustür zu", lang: de, intent: close_object, entities: { object: front_door } }
- { text: "Das Rollo in der Küche runterlassen, bitte", lang: de, intent: close_object, entities: { object: kitchen_blinds } }
- { text: "Könntest du das Garagentor schließen?", lang: de, intent: close_object, entities: { object: garage_door } }
# switch_on
- { text: "Mach den Fernseher an", lang: de, intent: switch_on, entities: { device: tv } }
- { text: "Schalte bitte die Kaffeemaschine ein", lang: de, intent: switch_on, entities: { device: coffee_machine } }
- { text: "Licht im Flur an", lang: de, intent: switch_on, entities: { device: hallway_light } }
- { text: "Die Heizung muss angemacht werden", lang: de, intent: switch_on, entities: { device: heating } }
# switch_off
- { text: "Schalt die Schreibtischlampe aus", lang: de, intent: switch_off, entities: { device: desk_lamp } }
- { text: "Kannst du das Badlicht ausschalten?", lang: de, intent: switch_off, entities: { device: bathroom_light } }
- { text: "Der Staubsauger soll ausgeschaltet werden", lang: de, intent: switch_off, entities: { device: vacuum_cleaner } }
# follow_person
- { text: "Folge Oma", lang: de, intent: follow_person, entities: { person: grandma } }
- { text: "Kiwi, lauf Papa hinterher", lang: de, intent: follow_person, entities: { person: papa } }
- { text: "Folg mir", lang: de, intent: follow_person, entities: {} }
# out-of-scope robot commands
- { text: "Poliere das Weinglas", lang: de, intent: none, entities: {} }
- { text: "Wirf Ben den Ball zu", lang: de, intent: none, entities: {} }
- { text: "Staple die Teller im Küchenschrank", lang: de, intent: none, entities: {} }
- { text: "Zähl mal die Löffel in der Besteckschublade", lang: de, intent: none, entities: {} }
- { text: "Lade mein Handy auf", lang: de, intent: none, entities: {} }
- { text: "Saug mal das Wohnzimmer", lang: de, intent: none, entities: {} }
- { text: "Schneid das Brot in Scheiben", lang: de, intent: none, entities: {} }
- { text: "Dreh dich mal im Kreis", lang: de, intent: none, entities: {} }
- { text: "Das hier ist die Küche", lang: de, intent: none, entities: {} }
- { text: "Häng das Handtuch auf dem Balkon auf", lang: de, intent: none, entities: {} }
# small talk
- { text: "Danke, Robi!", lang: de, intent: none, entities: {} }
- { text: "Guten Morgen", lang: de, intent: none, entities: {} }
- { text: "Wie geht's dir?", lang: de, intent: none, entities: {} }
- { text: "Erzähl mir einen Witz", lang: de, intent: none, entities: {} }
# unknown mentions
- { text: "Bring mir die grüne Tasse", lang: de, intent: bring_object, entities: {}, unknown: { object: "grüne Tasse" } }
- { text: "Fahr in den Keller", lang: de, intent: go_to, entities: {}, unknown: { destination: "Keller" } }
- { text: "Mach die Mikrowelle an", lang: de, intent: switch_on, entities: {}, unknown: { device: "Mikrowelle" } }
- { text: "Bring das Paket zu Onkel Hans", lang: de, intent: take_object, entities: { object: parcel }, unknown: { person: "Onkel Hans" } }
- { text: "Wo ist mein Reisepass?", lang: de, intent: find_object, entities: {}, unknown: { object: "Reisepass" } }
