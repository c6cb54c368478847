# Things in the flat the robot can pick up. Some labels are compounds whose first
# word is itself the label of something else ("glass bottle", "coffee mug",
# "paper box", "water glass", "TV remote", "orange juice", "car keys").

# --- Cups, mugs, glasses ----------------------------------------------------------
red_cup:
  concepts: [Cup]
  labels: {en: [red cup], de: [rote Tasse]}
  properties: {location: kitchen_cupboard, weight_g: 250}
blue_cup:
  concepts: [Cup]
  labels: {en: [blue cup], de: [blaue Tasse]}
  properties: {location: dining_table, weight_g: 250, clean: false}
tea_cup:
  concepts: [Cup]
  labels: {en: [tea cup, grandma's teacup], de: [Teetasse, Omas Teetasse]}
  properties: {location: sideboard, weight_g: 200, owner: grandma}
coffee_mug:
  concepts: [Mug]
  labels: {en: [coffee mug, my coffee mug], de: [Kaffeetasse, Kaffeebecher]}
  properties: {location: kitchen_counter, weight_g: 350}
anna_mug:
  concepts: [Mug]
  labels: {en: [Anna's mug, unicorn mug], de: [Annas Becher, Einhornbecher]}
  properties: {location: kids_desk, weight_g: 300, owner: anna, empty: false}
papa_mug:
  concepts: [Mug]
  labels: {en: [dad's mug, big mug], de: [Papas Becher, großer Becher]}
  properties: {location: desk, weight_g: 400, owner: papa, clean: false}
water_glass:
  concepts: [DrinkingGlass]
  labels: {en: [water glass, glass of water], de: [Wasserglas, Glas Wasser]}
  properties: {location: bedside_table, weight_g: 200, empty: false}
wine_glass:
  concepts: [DrinkingGlass]
  labels: {en: [wine glass], de: [Weinglas]}
  properties: {location: sideboard, weight_g: 180}
juice_glass:
  concepts: [DrinkingGlass]
  labels: {en: [juice glass, small glass], de: [Saftglas, kleines Glas]}
  properties: {location: kitchen_table, weight_g: 150, clean: false}
beer_glass:
  concepts: [DrinkingGlass]
  labels: {en: [beer glass, pint glass], de: [Bierglas]}
  properties: {location: kitchen_cupboard, weight_g: 300}

# --- Plates, bowls, cutlery -------------------------------------------------------
dinner_plate:
  concepts: [Plate]
  labels: {en: [dinner plate, big plate], de: [Essteller, flacher Teller]}
  properties: {location: kitchen_cupboard, weight_g: 500}
dessert_plate:
  concepts: [Plate]
  labels: {en: [dessert plate, small plate], de: [Dessertteller, kleiner Teller]}
  properties: {location: dining_table, weight_g: 300, clean: false}
paper_plate:
  concepts: [Plate]
  labels: {en: [paper plate], de: [Pappteller, Papierteller]}
  properties: {location: pantry_shelf, weight_g: 20, material: paper}
soup_bowl:
  concepts: [Bowl]
  labels: {en: [soup bowl], de: [Suppenschüssel, Suppenteller]}
  properties: {location: kitchen_cupboard, weight_g: 450}
cereal_bowl:
  concepts: [Bowl]
  labels: {en: [cereal bowl, muesli bowl], de: [Müslischale, Müslischüssel]}
  properties: {location: kitchen_table, weight_g: 300, clean: false}
fruit_bowl:
  concepts: [Bowl]
  labels: {en: [fruit bowl], de: [Obstschale, Obstschüssel]}
  properties: {location: dining_table, weight_g: 900, empty: false}
spoon:
  concepts: [Cutlery]
  labels: {en: [spoon, teaspoon], de: [Löffel, Teelöffel]}
  properties: {location: kitchen_counter, weight_g: 30}
fork:
  concepts: [Cutlery]
  labels: {en: [fork], de: [Gabel]}
  properties: {location: dining_table, weight_g: 40}
bread_knife:
  concepts: [Cutlery]
  labels: {en: [bread knife, knife], de: [Brotmesser, Messer]}
  properties: {location: kitchen_counter, weight_g: 120}

# --- Bottles and drinks -----------------------------------------------------------
water_bottle:
  concepts: [Bottle]
  labels: {en: [water bottle, bottle of water, water], de: [Wasserflasche, Flasche Wasser, Wasser]}
  properties: {location: fridge, weight_g: 1100, material: plastic}
glass_bottle:
  concepts: [Bottle]
  labels: {en: [glass bottle], de: [Glasflasche]}
  properties: {location: pantry_shelf, weight_g: 700, material: glass, empty: true}
wine_bottle:
  concepts: [Bottle]
  labels: {en: [wine bottle, bottle of wine, red wine], de: [Weinflasche, Flasche Wein, Rotwein]}
  properties: {location: sideboard, weight_g: 1300, material: glass}
beer_bottle:
  concepts: [Bottle, Drink]
  labels: {en: [beer, bottle of beer, beer bottle], de: [Bier, Flasche Bier, Bierflasche]}
  properties: {location: fridge, weight_g: 600, material: glass}
milk:
  concepts: [Drink]
  labels: {en: [milk, milk carton, carton of milk], de: [Milch, Milchtüte, Packung Milch]}
  properties: {location: fridge, weight_g: 1050}
orange_juice:
  concepts: [Drink]
  labels: {en: [orange juice, juice], de: [Orangensaft, Saft, O-Saft]}
  properties: {location: fridge, weight_g: 1050}
thermos_flask:
  concepts: [Bottle]
  labels: {en: [thermos, thermos flask, flask], de: [Thermoskanne, Thermosflasche]}
  properties: {location: kitchen_counter, weight_g: 600, material: steel}

# --- Food (the fruit lay `location: fruit_bowl` first: the dialogue then refuses it, "The
# apple is part of the fruit bowl ...; I cannot take it on its own") ---------------------------------------------------------------------------
apple:
  concepts: [Fruit]
  labels: {en: [apple, green apple], de: [Apfel, grüner Apfel]}
  properties: {location: dining_table, weight_g: 180}
banana:
  concepts: [Fruit]
  labels: {en: [banana], de: [Banane]}
  properties: {location: dining_table, weight_g: 150}
orange:
  concepts: [Fruit]
  labels: {en: [orange], de: [Orange, Apfelsine]}
  properties: {location: dining_table, weight_g: 200}
pear:
  concepts: [Fruit]
  labels: {en: [pear], de: [Birne]}
  properties: {location: kitchen_counter, weight_g: 170}
coffee_beans:
  concepts: [Food]
  labels: {en: [coffee, coffee beans, bag of coffee], de: [Kaffee, Kaffeebohnen, Kaffeepackung]}
  properties: {location: pantry_shelf, weight_g: 500}
tea_box:
  concepts: [Food, Box]
  labels: {en: [tea, box of tea, tea box], de: [Tee, Teedose, Teeschachtel]}
  properties: {location: pantry_shelf, weight_g: 100}
cereal_box:
  concepts: [Food, Box]
  labels: {en: [cereal, cereal box, muesli], de: [Müsli, Müslipackung, Cornflakes]}
  properties: {location: pantry_shelf, weight_g: 500}
butter:
  concepts: [Food]
  labels: {en: [butter], de: [Butter]}
  properties: {location: fridge, weight_g: 250}
cheese:
  concepts: [Food]
  labels: {en: [cheese], de: [Käse]}
  properties: {location: fridge, weight_g: 300}
jam:
  concepts: [Food]
  labels: {en: [jam, jar of jam, strawberry jam], de: [Marmelade, Erdbeermarmelade, Glas Marmelade]}
  properties: {location: kitchen_cupboard, weight_g: 450}
bread:
  concepts: [Food]
  labels: {en: [bread, loaf of bread], de: [Brot, Brotlaib]}
  properties: {location: kitchen_counter, weight_g: 750}
salt:
  concepts: [Food]
  labels: {en: [salt, salt shaker], de: [Salz, Salzstreuer]}
  properties: {location: dining_table, weight_g: 120}
chocolate:
  concepts: [Food]
  labels: {en: [chocolate, bar of chocolate], de: [Schokolade, Tafel Schokolade]}
  properties: {location: pantry_shelf, weight_g: 100}

# --- Boxes --------------------------------------------------------------------------
paper_box:
  concepts: [Box]
  labels: {en: [paper box, cardboard box], de: [Papierschachtel, Pappkarton, Pappschachtel]}
  properties: {location: office_shelf, weight_g: 300, material: paper}
shoe_box:
  concepts: [Box]
  labels: {en: [shoe box], de: [Schuhkarton]}
  properties: {location: wardrobe, weight_g: 400, material: paper}
lego_box:
  concepts: [Box, Toy]
  labels: {en: [Lego box, box of Lego, Lego], de: [Legokiste, Lego]}
  properties: {location: toy_box, weight_g: 1500, owner: anna}
parcel:
  concepts: [Box]
  labels: {en: [parcel, package], de: [Paket, Päckchen]}
  properties: {location: hall_table, weight_g: 2000}
tissue_box:
  concepts: [Box]
  labels: {en: [tissues, box of tissues, tissue box], de: [Taschentücher, Taschentuchbox]}
  properties: {location: coffee_table, weight_g: 150}

# --- Living room and hallway ----------------------------------------------------
remote_control:
  concepts: [Electronics]
  labels: {en: [remote control, remote, TV remote], de: [Fernbedienung, TV-Fernbedienung]}
  properties: {location: sofa, weight_g: 150}
house_keys:
  concepts: [HouseholdItem]
  labels: {en: [keys, house keys, my keys, key], de: [Schlüssel, Hausschlüssel, Schlüsselbund]}
  properties: {location: hall_table, weight_g: 80, material: metal}
car_keys:
  concepts: [HouseholdItem]
  labels: {en: [car keys, car key], de: [Autoschlüssel]}
  properties: {location: hall_table, weight_g: 60, material: metal}
wallet:
  concepts: [HouseholdItem]
  labels: {en: [wallet, purse], de: [Geldbörse, Portemonnaie, Geldbeutel]}
  properties: {location: hall_table, weight_g: 120, material: leather}
umbrella:
  concepts: [HouseholdItem]
  labels: {en: [umbrella], de: [Regenschirm, Schirm]}
  properties: {location: shoe_cabinet, weight_g: 400}
newspaper:
  concepts: [HouseholdItem]
  labels: {en: [newspaper, paper, today's paper], de: [Zeitung, Tageszeitung]}
  properties: {location: coffee_table, weight_g: 200, material: paper}
magazine:
  concepts: [HouseholdItem]
  labels: {en: [magazine, TV guide], de: [Zeitschrift, Magazin, Fernsehzeitung]}
  properties: {location: coffee_table, weight_g: 150, material: paper}
cushion:
  concepts: [Textile]
  labels: {en: [cushion, sofa cushion], de: [Sofakissen, Zierkissen]}
  properties: {location: sofa, weight_g: 400}
blanket:
  concepts: [Textile]
  labels: {en: [blanket, throw, wool blanket], de: [Kuscheldecke, Wolldecke]}
  properties: {location: sofa, weight_g: 1200}

# --- Books ----------------------------------------------------------------------------
cookbook:
  concepts: [Book]
  labels: {en: [cookbook, cookery book, recipe book], de: [Kochbuch, Rezeptbuch]}
  properties: {location: kitchen_counter, weight_g: 900}
novel:
  concepts: [Book]
  labels: {en: [novel, my novel, crime novel], de: [Roman, Krimi]}
  properties: {location: bedside_table, weight_g: 450}
harry_potter:
  concepts: [Book]
  labels: {en: [Harry Potter, Harry Potter book], de: [Harry Potter, Harry-Potter-Buch]}
  properties: {location: kids_desk, weight_g: 600, owner: anna}
photo_album:
  concepts: [Book]
  labels: {en: [photo album, family album], de: [Fotoalbum, Familienalbum]}
  properties: {location: bookshelf, weight_g: 1400}
atlas:
  concepts: [Book]
  labels: {en: [atlas, world atlas], de: [Atlas, Weltatlas]}
  properties: {location: bookshelf, weight_g: 1800}

# --- Electronics ----------------------------------------------------------------
smartphone:
  concepts: [Electronics]
  labels: {en: [phone, mobile phone, smartphone, mobile], de: [Handy, Smartphone, Telefon]}
  properties: {location: sofa, weight_g: 190}
anna_phone:
  concepts: [Electronics]
  labels: {en: [Anna's phone], de: [Annas Handy]}
  properties: {location: kids_room, weight_g: 170, owner: anna}
tablet:
  concepts: [Electronics]
  labels: {en: [tablet, iPad], de: [Tablet, iPad]}
  properties: {location: coffee_table, weight_g: 480}
laptop:
  concepts: [Electronics]
  labels: {en: [laptop, notebook computer, computer], de: [Laptop, Notebook, Rechner]}
  properties: {location: desk, weight_g: 1800}
laptop_charger:
  concepts: [Electronics]
  labels: {en: [laptop charger, power adapter], de: [Laptop-Ladegerät, Netzteil]}
  properties: {location: desk, weight_g: 300}
phone_charger:
  concepts: [Electronics]
  labels: {en: [phone charger, charging cable], de: [Handyladegerät, Ladekabel]}
  properties: {location: bedside_table, weight_g: 80}
headphones:
  concepts: [Electronics]
  labels: {en: [headphones, headset], de: [Kopfhörer]}
  properties: {location: desk, weight_g: 250}
alarm_clock:
  concepts: [Electronics]
  labels: {en: [alarm clock], de: [Wecker]}
  properties: {location: bedside_table, weight_g: 300}
flashlight:
  concepts: [Electronics]
  labels: {en: [flashlight, torch], de: [Taschenlampe]}
  properties: {location: garage_shelf, weight_g: 250}

# --- Glasses ------------------------------------------------------------------------
reading_glasses:
  concepts: [HouseholdItem]
  labels: {en: [reading glasses, glasses, my glasses, grandpa's glasses, spectacles], de: [Lesebrille, Brille, meine Brille, Opas Brille]}
  properties: {location: armchair, weight_g: 30, owner: grandpa}
glasses_case:
  concepts: [HouseholdItem]
  labels: {en: [glasses case, my glasses case, spectacle case], de: [Brillenetui, mein Brillenetui]}
  properties: {location: bedside_table, weight_g: 60}
sunglasses:
  concepts: [HouseholdItem]
  labels: {en: [sunglasses, sun glasses], de: [Sonnenbrille]}
  properties: {location: hall_table, weight_g: 35}

# --- Medicine -----------------------------------------------------------------------
aspirin:
  concepts: [Medicine]
  labels: {en: [aspirin, headache pills, painkillers], de: [Aspirin, Kopfschmerztabletten, Schmerztabletten]}
  properties: {location: bathroom_cabinet, weight_g: 40}
grandpa_pills:
  concepts: [Medicine]
  labels: {en: [grandpa's pills, blood pressure pills, heart pills], de: [Opas Tabletten, Blutdrucktabletten, Herztabletten]}
  properties: {location: kitchen_counter, weight_g: 50, owner: grandpa}
cough_syrup:
  concepts: [Medicine]
  labels: {en: [cough syrup, cough medicine], de: [Hustensaft]}
  properties: {location: bathroom_cabinet, weight_g: 200}
vitamins:
  concepts: [Medicine]
  labels: {en: [vitamins, vitamin tablets], de: [Vitamine, Vitamintabletten]}
  properties: {location: kitchen_cupboard, weight_g: 90}
thermometer:
  concepts: [Medicine]
  labels: {en: [thermometer, fever thermometer], de: [Thermometer, Fieberthermometer]}
  properties: {location: bathroom_cabinet, weight_g: 40}
first_aid_kit:
  concepts: [Medicine]
  labels: {en: [first aid kit, first-aid box], de: [Verbandskasten, Erste-Hilfe-Kasten]}
  properties: {location: bathroom_cabinet, weight_g: 800}

# --- Bathroom and bedroom ---------------------------------------------------------
toothbrush:
  concepts: [HouseholdItem]
  labels: {en: [toothbrush], de: [Zahnbürste]}
  properties: {location: washbasin, weight_g: 20}
toothpaste:
  concepts: [HouseholdItem]
  labels: {en: [toothpaste], de: [Zahnpasta, Zahncreme]}
  properties: {location: washbasin, weight_g: 100}
shampoo:
  concepts: [Bottle]
  labels: {en: [shampoo, shampoo bottle], de: [Shampoo, Shampooflasche]}
  properties: {location: washbasin, weight_g: 300, material: plastic}
soap:
  concepts: [HouseholdItem]
  labels: {en: [soap, bar of soap], de: [Seife, Stück Seife]}
  properties: {location: washbasin, weight_g: 100}
towel:
  concepts: [Textile]
  labels: {en: [towel, hand towel], de: [Handtuch]}
  properties: {location: bathroom, weight_g: 300}
bath_towel:
  concepts: [Textile]
  labels: {en: [bath towel, big towel], de: [Badetuch, Badehandtuch]}
  properties: {location: wardrobe, weight_g: 700}
pillow:
  concepts: [Textile]
  labels: {en: [pillow], de: [Kopfkissen, Kissen]}
  properties: {location: bed, weight_g: 600}
slippers:
  concepts: [Textile]
  labels: {en: [slippers, house shoes], de: [Hausschuhe, Pantoffeln]}
  properties: {location: bed, weight_g: 400}
laundry_basket:
  concepts: [HouseholdItem]
  labels: {en: [laundry basket, washing basket, laundry], de: [Wäschekorb, Wäsche]}
  properties: {location: bathroom, weight_g: 2500, material: plastic}

# --- Toys ---------------------------------------------------------------------------
teddy_bear:
  concepts: [Toy]
  labels: {en: [teddy bear, teddy, Anna's teddy], de: [Teddybär, Teddy, Annas Teddy]}
  properties: {location: kids_room, weight_g: 300, owner: anna}
football:
  concepts: [Toy]
  labels: {en: [ball, football], de: [Ball, Fußball]}
  properties: {location: garage, weight_g: 430}
dog_toy:
  concepts: [Toy]
  labels: {en: [dog toy, squeaky toy], de: [Hundespielzeug, Quietschtier]}
  properties: {location: living_room, weight_g: 80}

# --- Office and garage -------------------------------------------------------------
scissors:
  concepts: [Tool]
  labels: {en: [scissors, pair of scissors], de: [Schere]}
  properties: {location: desk, weight_g: 90}
pen:
  concepts: [HouseholdItem]
  labels: {en: [pen, ballpoint pen], de: [Kugelschreiber, Stift, Kuli]}
  properties: {location: desk, weight_g: 15}
letters:
  concepts: [HouseholdItem]
  labels: {en: [letters, mail, post], de: [Briefe, Post]}
  properties: {location: hall_table, weight_g: 100, material: paper}
hammer:
  concepts: [Tool]
  labels: {en: [hammer], de: [Hammer]}
  properties: {location: garage_workbench, weight_g: 600, material: steel}
screwdriver:
  concepts: [Tool]
  labels: {en: [screwdriver], de: [Schraubenzieher, Schraubendreher]}
  properties: {location: garage_workbench, weight_g: 150}
cordless_drill:
  concepts: [Tool]
  labels: {en: [drill, cordless drill], de: [Bohrmaschine, Akkuschrauber]}
  properties: {location: garage_shelf, weight_g: 1600}
tape_measure:
  concepts: [Tool]
  labels: {en: [tape measure, measuring tape], de: [Maßband, Zollstock]}
  properties: {location: garage_shelf, weight_g: 200}
watering_can:
  concepts: [HouseholdItem]
  labels: {en: [watering can], de: [Gießkanne]}
  properties: {location: balcony, weight_g: 900, material: plastic}
# Too heavy for any robot: the planner should say so.
toolbox:
  concepts: [Tool, Box]
  labels: {en: [toolbox, tool box], de: [Werkzeugkasten, Werkzeugkiste]}
  properties: {location: garage_shelf, weight_g: 8000, material: steel}
