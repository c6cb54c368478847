# MRK4.0 places and wristwatch components (thesis §7.2/§7.3.1).
# Locations carry the thesis numbers 1–5 and x/y coordinates in metres.

storage:
  concepts: [Location]
  labels: {en: [storage, storage shelf, warehouse, stock], de: [Lager, Lagerregal]}
  properties: {number: 1, x: 0.0, y: 0.0}
yumi_cell:
  concepts: [Location]
  labels: {en: [YuMi cell, gluing station, YuMi], de: [YuMi-Zelle, Klebestation]}
  properties: {number: 2, x: 6.0, y: 0.0}
kuka_cell:
  concepts: [Location]
  labels: {en: [Kuka cell, inspection station], de: [Kuka-Zelle, Prüfstation]}
  properties: {number: 3, x: 6.0, y: 5.0}
workbench:
  concepts: [Location]
  labels: {en: [workbench, my workbench, my place, my workplace, here], de: [Werkbank, Arbeitsplatz, hier]}
  properties: {number: 4, x: 0.0, y: 5.0}
shipping:
  concepts: [Location]
  labels: {en: [shipping table, shipping, shipment desk, shipping station], de: [Versandtisch, Versand]}
  properties: {number: 5, x: 12.0, y: 2.5}

# The drone's flight zone: locations 1–4 (yellow in Fig. 73).
drone_zone:
  concepts: [Zone]
  labels: {en: [drone zone, flight zone], de: [Flugzone]}
  properties:
    locations: [storage, yumi_cell, kuka_cell, workbench]

# --- Housings (Fig. 75). ------------------------------------------------------
edelgold_b_minus:
  concepts: [EdelmeierHousing, GoldFinish]
  labels:
    en: ["EdelGold B-", "EdelGold B minus", "Edelgold B minus housing", "gold housing"]
    de: ["EdelGold B-", "EdelGold B minus", "Goldgehäuse"]
  properties:
    location: storage
    weight_g: 180
    finish: gold
    hc_diameter_mm: 42
    glass_diameter_mm: 45
    lug_width_mm: 20
    screw_diameter_mm: 1.0
    hole_depth_mm: 3.5

edelgold_a_plus:
  concepts: [EdelmeierHousing, GoldFinish]
  labels:
    en: ["EdelGold A+", "EdelGold A plus", "Edelgold A plus housing"]
    de: ["EdelGold A+", "EdelGold A plus"]
  properties:
    location: storage
    weight_g: 170
    finish: gold
    hc_diameter_mm: 38
    glass_diameter_mm: 40
    lug_width_mm: 18
    screw_diameter_mm: 1.0
    hole_depth_mm: 3.5

berger_classic:
  concepts: [BergerHousing]
  labels:
    en: ["Berger Classic", "Berger classic housing", "steel housing"]
    de: ["Berger Classic", "Stahlgehäuse"]
  properties:
    location: storage
    weight_g: 120
    finish: steel
    hc_diameter_mm: 38
    glass_diameter_mm: 40
    lug_width_mm: 18
    screw_diameter_mm: 1.2
    hole_depth_mm: 4.0

# --- Clockworks. --------------------------------------------------------------
precise_clock_a3:
  concepts: [ScrewedClockwork]
  labels:
    en: ["Precise Clock A3", "Precise Clock A 3", "A3 clockwork"]
    de: ["Precise Clock A3", "Uhrwerk A3"]
  properties:
    location: storage
    weight_g: 40
    finish: brass
    hc_diameter_mm: 42
    glass_diameter_mm: 45
    screw_diameter_mm: 1.0
    hole_depth_mm: 3.0

precise_clock_b2:
  concepts: [GluedClockwork]
  labels:
    en: ["Precise Clock B2", "Precise Clock B 2", "B2 clockwork"]
    de: ["Precise Clock B2", "Uhrwerk B2"]
  properties:
    location: storage
    weight_g: 35
    finish: brass
    hc_diameter_mm: 38
    glass_diameter_mm: 40

# --- Cover glasses. -----------------------------------------------------------
crystalclear_45mm:
  concepts: [CoverGlass]
  labels:
    en: ["Crystalclear 45mm", "Crystalclear 45 mm", "Crystalclear 45 millimetre", "45 mm cover glass"]
    de: ["Crystalclear 45mm", "Crystalclear 45 Millimeter", "45-mm-Deckglas"]
  properties:
    location: storage
    weight_g: 8
    glass_diameter_mm: 45

crystalclear_40mm:
  concepts: [CoverGlass]
  labels:
    en: ["Crystalclear 40mm", "Crystalclear 40 mm", "Crystalclear 40 millimetre", "40 mm cover glass"]
    de: ["Crystalclear 40mm", "Crystalclear 40 Millimeter", "40-mm-Deckglas"]
  properties:
    location: storage
    weight_g: 7
    glass_diameter_mm: 40

# --- Bands. -------------------------------------------------------------------
brown_leather_band:
  concepts: [LeatherBand]
  labels:
    en: [brown leather band, brown leather strap, brown band]
    de: [braunes Lederarmband, Lederarmband braun]
  properties: {location: storage, weight_g: 25, colour: brown, lug_width_mm: 20, manufacturer: Berger}

black_leather_band:
  concepts: [LeatherBand]
  labels:
    en: [black leather band, black leather strap, black band]
    de: [schwarzes Lederarmband, Lederarmband schwarz]
  properties: {location: storage, weight_g: 25, colour: black, lug_width_mm: 18, manufacturer: Berger}

steel_band:
  concepts: [SteelBand]
  labels:
    en: [steel band, steel bracelet, metal band]
    de: [Stahlarmband, Metallarmband]
  properties: {location: storage, weight_g: 60, colour: silver, lug_width_mm: 20, manufacturer: Edelmeier}

# --- Screws (Fig. 76, green frame): one box per kind. ---------------------------
screws_m1_3mm:
  concepts: [WatchScrew]
  labels:
    en: ["M1 screws 3 mm", "short M1 screws", "M1 x 3 screws"]
    de: ["M1-Schrauben 3 mm", "kurze M1-Schrauben"]
  properties: {location: storage, weight_g: 2, screw_diameter_mm: 1.0, screw_length_mm: 3.0, count: 40, manufacturer: Edelmeier}

screws_m1_5mm:
  concepts: [WatchScrew]
  labels:
    en: ["M1 screws 5 mm", "long M1 screws", "M1 x 5 screws"]
    de: ["M1-Schrauben 5 mm", "lange M1-Schrauben"]
  properties: {location: storage, weight_g: 3, screw_diameter_mm: 1.0, screw_length_mm: 5.0, count: 40, manufacturer: Edelmeier}

screws_m1_2_3mm:
  concepts: [WatchScrew]
  labels:
    en: ["M1.2 screws 3 mm", "M1.2 screws", "Berger screws"]
    de: ["M1,2-Schrauben 3 mm", "Berger-Schrauben"]
  properties: {location: storage, weight_g: 2, screw_diameter_mm: 1.2, screw_length_mm: 3.0, count: 40, manufacturer: Berger}
