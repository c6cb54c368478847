# More stock of the MRK4.0 catalogue (thesis Fig. 75 shows only a selection): a second
# EdelGold housing, a silver Berger housing and a Swiss-made clockwork, all in storage.
# Workers name these in the held-out NLU sentences (tasks/mrk40/eval/nlu.yaml).

edelgold_b_plus:
  concepts: [EdelmeierHousing, GoldFinish]
  labels:
    en: ["EdelGold B+", "EdelGold B plus", "Edelgold B plus housing"]
    de: ["EdelGold B+", "EdelGold B plus"]
  properties:
    location: storage
    weight_g: 185
    finish: gold
    hc_diameter_mm: 42
    glass_diameter_mm: 45
    lug_width_mm: 20
    screw_diameter_mm: 1.0
    hole_depth_mm: 3.5

silverline_c2:
  concepts: [BergerHousing]
  labels:
    en: ["SilverLine C2", "SilverLine C 2", "silver housing"]
    de: ["SilverLine C2", "Silbergehäuse"]
  properties:
    location: storage
    weight_g: 125
    finish: silver
    hc_diameter_mm: 38
    glass_diameter_mm: 40
    lug_width_mm: 18
    screw_diameter_mm: 1.2
    hole_depth_mm: 4.0

swiss_motion_s1:
  concepts: [ScrewedClockwork]
  labels:
    en: ["Swiss Motion S1", "Swiss Motion S 1", "S1 clockwork"]
    de: ["Swiss Motion S1", "Uhrwerk S1"]
  properties:
    location: storage
    weight_g: 38
    finish: brass
    manufacturer: Swiss Motion
    hc_diameter_mm: 38
    glass_diameter_mm: 40
    screw_diameter_mm: 1.2
    hole_depth_mm: 3.0
