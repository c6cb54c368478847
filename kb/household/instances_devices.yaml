# Things the robot switches on/off or opens/closes.

# --- Ceiling lights: fixtures with their own place AND devices -------------------------
kitchen_light:
  concepts: [CeilingLight]
  labels: {en: [kitchen light, light in the kitchen, kitchen ceiling light], de: [Küchenlicht, Küchenlampe, Licht in der Küche]}
  properties: {location: kitchen}
living_room_light:
  concepts: [CeilingLight]
  labels: {en: [living room light, light in the living room, ceiling light], de: [Wohnzimmerlicht, Wohnzimmerlampe, Licht im Wohnzimmer, Deckenlampe]}
  properties: {location: living_room}
bedroom_light:
  concepts: [CeilingLight]
  labels: {en: [bedroom light, light in the bedroom], de: [Schlafzimmerlicht, Schlafzimmerlampe, Licht im Schlafzimmer]}
  properties: {location: bedroom}
hallway_light:
  concepts: [CeilingLight, Location]
  labels: {en: [hallway light, hall light, light in the hall], de: [Flurlicht, Flurlampe, Licht im Flur]}
  properties: {x: 6.0, y: 5.0, location: hallway}
bathroom_light:
  concepts: [CeilingLight]
  labels: {en: [bathroom light, light in the bathroom], de: [Badlicht, Badezimmerlicht, Licht im Bad]}
  properties: {location: bathroom}
dining_room_light:
  concepts: [CeilingLight]
  labels: {en: [dining room light, light over the table], de: [Esszimmerlicht, Esszimmerlampe, Licht über dem Tisch]}
  properties: {location: dining_room}
garage_light:
  concepts: [CeilingLight]
  labels: {en: [garage light, light in the garage], de: [Garagenlicht, Licht in der Garage]}
  properties: {location: garage}

# --- Lamps ------------------------------------------------------------------------
floor_lamp:
  concepts: [Lamp]
  labels: {en: [floor lamp, reading lamp, standard lamp], de: [Stehlampe, Leselampe]}
  properties: {location: armchair, weight_g: 4000}
bedside_lamp:
  concepts: [Lamp]
  labels: {en: [bedside lamp, night light], de: [Nachttischlampe, Nachtlicht]}
  properties: {location: bedside_table, weight_g: 900}
desk_lamp:
  concepts: [Lamp]
  labels: {en: [desk lamp, office lamp], de: [Schreibtischlampe, Bürolampe]}
  properties: {location: desk, weight_g: 1100}

# --- Appliances ---------------------------------------------------------------------
tv:
  concepts: [Device]
  labels: {en: [TV, television, telly], de: [Fernseher, TV, Fernsehen, Glotze]}
  properties: {location: tv_stand, weight_g: 12000}
coffee_machine:
  concepts: [Device]
  labels: {en: [coffee machine, coffee maker, espresso machine], de: [Kaffeemaschine, Kaffeevollautomat]}
  properties: {location: kitchen_counter, weight_g: 9000}
kettle:
  concepts: [Device]
  labels: {en: [kettle, electric kettle], de: [Wasserkocher]}
  properties: {location: kitchen_counter, weight_g: 1200}
kitchen_radio:
  concepts: [Device]
  labels: {en: [radio, kitchen radio], de: [Radio, Küchenradio]}
  properties: {location: kitchen_counter, weight_g: 1500}
fan:
  concepts: [Device]
  labels: {en: [fan, ventilator], de: [Ventilator, Lüfter]}
  properties: {location: bedroom, weight_g: 3000}
washing_machine:
  concepts: [Appliance]
  labels: {en: [washing machine, washer], de: [Waschmaschine]}
  properties: {location: laundry_corner, weight_g: 70000}
heating:
  concepts: [Device]
  labels: {en: [heating, heater, radiator], de: [Heizung, Heizkörper]}
  properties: {location: living_room, weight_g: 30000}
printer:
  concepts: [Device]
  labels: {en: [printer], de: [Drucker]}
  properties: {location: office_shelf, weight_g: 7000}
vacuum_cleaner:
  concepts: [Device]
  labels: {en: [vacuum cleaner, hoover, vacuum], de: [Staubsauger]}
  properties: {location: hallway, weight_g: 5000}

# --- Doors ------------------------------------------------------------------------
front_door:
  concepts: [Door]
  labels: {en: [front door, door, entrance door], de: [Haustür, Wohnungstür, Eingangstür]}
  properties: {location: hallway}
kitchen_door:
  concepts: [Door]
  labels: {en: [kitchen door], de: [Küchentür]}
  properties: {location: kitchen}
bedroom_door:
  concepts: [Door]
  labels: {en: [bedroom door], de: [Schlafzimmertür]}
  properties: {location: bedroom}
bathroom_door:
  concepts: [Door]
  labels: {en: [bathroom door], de: [Badezimmertür, Badtür]}
  properties: {location: bathroom}
balcony_door:
  concepts: [Door]
  labels: {en: [balcony door, terrace door], de: [Balkontür, Terrassentür]}
  properties: {location: living_room}
garage_door:
  concepts: [Door]
  labels: {en: [garage door], de: [Garagentor, Garagentür]}
  properties: {location: garage}
fridge_door:
  concepts: [Door]
  labels: {en: [fridge door, fridge], de: [Kühlschranktür, Kühlschrank]}
  properties: {location: fridge}
dishwasher_machine:
  concepts: [Appliance]
  labels: {en: [dishwasher, dishwasher door], de: [Spülmaschine, Geschirrspüler, Spülmaschinentür]}
  properties: {location: dishwasher, weight_g: 45000}
oven_door:
  concepts: [Door]
  labels: {en: [oven door, oven], de: [Ofentür, Backofen, Ofen]}
  properties: {location: kitchen_counter}

# --- Windows ------------------------------------------------------------------------
kitchen_window:
  concepts: [Window]
  labels: {en: [kitchen window], de: [Küchenfenster]}
  properties: {location: kitchen}
living_room_window:
  concepts: [Window]
  labels: {en: [living room window, big window], de: [Wohnzimmerfenster, großes Fenster]}
  properties: {location: living_room}
bedroom_window:
  concepts: [Window]
  labels: {en: [bedroom window], de: [Schlafzimmerfenster]}
  properties: {location: bedroom}
bathroom_window:
  concepts: [Window]
  labels: {en: [bathroom window], de: [Badfenster, Badezimmerfenster]}
  properties: {location: bathroom}

# --- Drawers ------------------------------------------------------------------------
cutlery_drawer:
  concepts: [Drawer]
  labels: {en: [cutlery drawer, kitchen drawer], de: [Besteckschublade, Küchenschublade]}
  properties: {location: kitchen_counter}
desk_drawer:
  concepts: [Drawer]
  labels: {en: [desk drawer], de: [Schreibtischschublade]}
  properties: {location: desk}
bedside_drawer:
  concepts: [Drawer]
  labels: {en: [bedside drawer, nightstand drawer], de: [Nachttischschublade]}
  properties: {location: bedside_table}

# --- Curtains -----------------------------------------------------------------------
living_room_curtains:
  concepts: [Curtain]
  labels: {en: [living room curtains, curtains], de: [Wohnzimmervorhänge, Vorhänge, Gardinen]}
  properties: {location: living_room}
bedroom_curtains:
  concepts: [Curtain]
  labels: {en: [bedroom curtains], de: [Schlafzimmervorhänge]}
  properties: {location: bedroom}
kitchen_blinds:
  concepts: [Curtain]
  labels: {en: [kitchen blinds, blinds], de: [Küchenrollo, Rollo, Jalousie]}
  properties: {location: kitchen}
