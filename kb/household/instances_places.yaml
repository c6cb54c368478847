# The flat (metres; x to the east, y to the north). Rooms are places; so is every
# piece of furniture things are put on or in (with the room it stands in).

hallway:
  concepts: [Room]
  labels: {en: [hallway, hall, corridor, entrance], de: [Flur, Diele, Eingang, Gang]}
  properties: {x: 6.0, y: 5.0}
kitchen:
  concepts: [Room]
  labels: {en: [kitchen], de: [Küche]}
  properties: {x: 2.0, y: 8.0}
dining_room:
  concepts: [Room]
  labels: {en: [dining room], de: [Esszimmer]}
  properties: {x: 5.0, y: 8.0}
living_room:
  concepts: [Room]
  labels: {en: [living room, lounge, sitting room], de: [Wohnzimmer, Stube]}
  properties: {x: 9.0, y: 8.0}
bedroom:
  concepts: [Room]
  labels: {en: [bedroom, master bedroom], de: [Schlafzimmer]}
  properties: {x: 10.0, y: 2.0}
kids_room:
  concepts: [Room]
  labels: {en: [kids room, children's room, Anna's room], de: [Kinderzimmer, Annas Zimmer]}
  properties: {x: 13.0, y: 5.0}
bathroom:
  concepts: [Room]
  labels: {en: [bathroom, bath], de: [Badezimmer, Bad]}
  properties: {x: 6.0, y: 1.5}
home_office:
  concepts: [Room]
  labels: {en: [home office, office, study], de: [Arbeitszimmer, Büro, Homeoffice]}
  properties: {x: 2.0, y: 2.0}
garage:
  concepts: [Room]
  labels: {en: [garage], de: [Garage]}
  properties: {x: 2.0, y: -3.0}
balcony:
  concepts: [Room]
  labels: {en: [balcony, terrace], de: [Balkon, Terrasse]}
  properties: {x: 10.0, y: 11.0}

# --- Kitchen ------------------------------------------------------------------------
kitchen_counter:
  concepts: [Furniture]
  labels: {en: [kitchen counter, counter, worktop], de: [Küchentheke, Arbeitsplatte, Theke]}
  properties: {x: 1.0, y: 9.0, room: kitchen}
kitchen_sink:
  concepts: [Furniture]
  labels: {en: [sink, kitchen sink], de: [Spüle, Spülbecken]}
  properties: {x: 2.0, y: 9.5, room: kitchen}
kitchen_cupboard:
  concepts: [Furniture]
  labels: {en: [kitchen cupboard, cupboard, kitchen cabinet], de: [Küchenschrank, Hängeschrank]}
  properties: {x: 3.0, y: 9.5, room: kitchen}
pantry_shelf:
  concepts: [Furniture]
  labels: {en: [pantry, pantry shelf, larder], de: [Vorratsregal, Speisekammer, Vorratsschrank]}
  properties: {x: 0.5, y: 6.5, room: kitchen}
kitchen_table:
  concepts: [Furniture]
  labels: {en: [kitchen table], de: [Küchentisch]}
  properties: {x: 2.5, y: 7.5, room: kitchen}
fridge:
  concepts: [Furniture]
  labels: {en: [fridge, refrigerator], de: [Kühlschrank]}
  properties: {x: 0.5, y: 8.0, room: kitchen}
dishwasher:
  concepts: [Furniture]
  labels: {en: [dishwasher], de: [Spülmaschine, Geschirrspüler]}
  properties: {x: 2.5, y: 9.5, room: kitchen}

# --- Dining room ----------------------------------------------------------------------
dining_table:
  concepts: [Furniture]
  labels: {en: [dining table, table], de: [Esstisch, Tisch]}
  properties: {x: 5.0, y: 8.2, room: dining_room}
sideboard:
  concepts: [Furniture]
  labels: {en: [sideboard, dresser in the dining room], de: [Sideboard, Anrichte]}
  properties: {x: 6.0, y: 9.5, room: dining_room}

# --- Living room ----------------------------------------------------------------------
sofa:
  concepts: [Furniture]
  labels: {en: [sofa, couch], de: [Sofa, Couch]}
  properties: {x: 9.0, y: 7.0, room: living_room}
coffee_table:
  concepts: [Furniture]
  labels: {en: [coffee table, living room table], de: [Couchtisch, Wohnzimmertisch]}
  properties: {x: 9.0, y: 8.0, room: living_room}
tv_stand:
  concepts: [Furniture]
  labels: {en: [TV stand, TV cabinet, TV table], de: [Fernsehtisch, Fernsehschrank, TV-Schrank]}
  properties: {x: 10.5, y: 9.5, room: living_room}
bookshelf:
  concepts: [Furniture]
  labels: {en: [bookshelf, bookcase, shelf], de: [Bücherregal, Regal]}
  properties: {x: 11.5, y: 7.0, room: living_room}
armchair:
  concepts: [Furniture]
  labels: {en: [armchair, grandpa's armchair, easy chair], de: [Sessel, Opas Sessel, Ohrensessel]}
  properties: {x: 8.0, y: 9.0, room: living_room}

# --- Bedroom ------------------------------------------------------------------------
bed:
  concepts: [Furniture]
  labels: {en: [bed, double bed], de: [Bett, Doppelbett]}
  properties: {x: 10.0, y: 1.5, room: bedroom}
bedside_table:
  concepts: [Furniture]
  labels: {en: [bedside table, nightstand, night table], de: [Nachttisch, Nachtkästchen]}
  properties: {x: 11.0, y: 1.0, room: bedroom}
wardrobe:
  concepts: [Furniture]
  labels: {en: [wardrobe, closet], de: [Kleiderschrank, Schrank]}
  properties: {x: 9.0, y: 0.5, room: bedroom}
chest_of_drawers:
  concepts: [Furniture]
  labels: {en: [chest of drawers, dresser], de: [Kommode]}
  properties: {x: 11.5, y: 3.0, room: bedroom}

# --- Kids room --------------------------------------------------------------------
kids_desk:
  concepts: [Furniture]
  labels: {en: [Anna's desk, kids desk], de: [Annas Schreibtisch, Kinderschreibtisch]}
  properties: {x: 13.5, y: 6.0, room: kids_room}
toy_box:
  concepts: [Furniture]
  labels: {en: [toy box, toy chest], de: [Spielzeugkiste, Spielkiste]}
  properties: {x: 12.5, y: 4.0, room: kids_room}

# --- Bathroom -------------------------------------------------------------------
washbasin:
  concepts: [Furniture]
  labels: {en: [washbasin, bathroom sink, basin], de: [Waschbecken, Waschtisch]}
  properties: {x: 6.5, y: 2.0, room: bathroom}
bathroom_cabinet:
  concepts: [Furniture]
  labels: {en: [bathroom cabinet, medicine cabinet, mirror cabinet], de: [Badezimmerschrank, Spiegelschrank, Medizinschrank]}
  properties: {x: 5.5, y: 0.5, room: bathroom}

# --- Home office ----------------------------------------------------------------
desk:
  concepts: [Furniture]
  labels: {en: [desk, office desk, writing desk], de: [Schreibtisch]}
  properties: {x: 1.5, y: 1.5, room: home_office}
office_shelf:
  concepts: [Furniture]
  labels: {en: [office shelf, filing shelf], de: [Büroregal, Aktenregal]}
  properties: {x: 0.5, y: 2.5, room: home_office}

# --- Hallway ---------------------------------------------------------------------
hall_table:
  concepts: [Furniture]
  labels: {en: [hall table, key table, sideboard in the hall], de: [Flurkommode, Schlüsselablage, Ablage im Flur]}
  properties: {x: 6.5, y: 4.5, room: hallway}
shoe_cabinet:
  concepts: [Furniture]
  labels: {en: [shoe cabinet, shoe rack], de: [Schuhschrank, Schuhregal]}
  properties: {x: 5.0, y: 4.5, room: hallway}
charging_station:
  concepts: [Furniture]
  labels: {en: [charging station, charger dock, docking station], de: [Ladestation, Ladestation des Roboters]}
  properties: {x: 7.0, y: 5.5, room: hallway}

# --- Garage ---------------------------------------------------------------------
garage_workbench:
  concepts: [Furniture]
  labels: {en: [workbench, garage workbench], de: [Werkbank, Hobelbank]}
  properties: {x: 1.0, y: -3.5, room: garage}
garage_shelf:
  concepts: [Furniture]
  labels: {en: [garage shelf, tool shelf], de: [Garagenregal, Werkzeugregal]}
  properties: {x: 3.0, y: -4.0, room: garage}
laundry_corner:
  concepts: [Furniture]
  labels: {en: [laundry corner, laundry area], de: [Waschecke, Wäscheecke]}
  properties: {x: 3.5, y: -2.0, room: garage}
