# MRK4.0 wristwatch factory (thesis §7.3.1, Figs. 75/76): object concepts.
# Built in (not written here): Object/ObjectEntity, LocationEntity, Location,
# Zone, Robot, RobotSkill + MoveSkill..EngraveSkill, GraspableEntity,
# StorableEntity, ScrewableEntity, GlueableEntity, MagneticEntity,
# PaintableEntity, InspectableEntity, Interface.

WatchComponent:
  parents: [Object, GraspableEntity, StorableEntity, InspectableEntity]
  doc: Every part of a wristwatch can be gripped, stored (transported) and inspected.
  properties:
    weight_g: {type: number, unit: g}
    manufacturer: {type: string}
    finish: {type: string}

# Fig. 75: gold surfaces are checked for scratches and only touched gently.
GoldFinish:
  parents: [InspectableEntity]
  properties:
    required_gripper: textile
    inspect_before_shipping: true

# --- Interfaces (Fig. 76, blue frame): parts sharing one fit when equal. ----
HousingClockworkInterface:
  parents: [Interface]
  properties:
    hc_diameter_mm: {type: number, unit: mm}
    hc_joining: {type: list, items: string}
  fit:
    - {property: hc_joining, op: overlap}

ClockworkCoverGlassInterface:
  parents: [Interface]
  properties:
    glass_diameter_mm: {type: number, unit: mm}

BandHousingInterface:
  parents: [Interface]
  properties:
    lug_width_mm: {type: number, unit: mm}

# --- Screw parameters (Fig. 76, green frame). -------------------------------
ScrewParameter:
  parents: [Interface]
  doc: The diameter must match; a screw must not be longer than the hole is deep.
  properties:
    screw_diameter_mm: {type: number, unit: mm}
  fit:
    - {left: WatchScrew.screw_length_mm, op: "<=", right: ScrewHole.hole_depth_mm}

ScrewHole:
  parents: [ScrewParameter]
  properties:
    hole_depth_mm: {type: number, unit: mm}

WatchScrew:
  parents: [WatchComponent, ScrewParameter, ScrewableEntity, MagneticEntity]
  labels:
    en: [screw, screws, watch screw]
    de: [Schraube, Schrauben]
  properties:
    screw_length_mm: {type: number, unit: mm}
    count: {type: integer}

# --- Components. -------------------------------------------------------------
Housing:
  parents: [WatchComponent, HousingClockworkInterface, ClockworkCoverGlassInterface, BandHousingInterface, ScrewHole]
  labels:
    en: [housing, watch housing, case, watch case]
    de: [Gehäuse, Uhrengehäuse]

EdelmeierHousing:
  parents: [Housing, GlueableEntity]
  override:
    manufacturer: Edelmeier
    hc_joining: [screw, glue]

BergerHousing:
  parents: [Housing]
  override:
    manufacturer: Berger
    hc_joining: [screw]

Clockwork:
  parents: [WatchComponent, HousingClockworkInterface, ClockworkCoverGlassInterface]
  labels:
    en: [clockwork, movement, watch movement]
    de: [Uhrwerk]
  override:
    manufacturer: Precise

ScrewedClockwork:
  parents: [Clockwork, ScrewHole]
  override:
    hc_joining: [screw]

GluedClockwork:
  parents: [Clockwork, GlueableEntity]
  override:
    hc_joining: [glue]

CoverGlass:
  parents: [WatchComponent, ClockworkCoverGlassInterface, GlueableEntity]
  labels:
    en: [cover glass, watch glass, crystal]
    de: [Deckglas, Uhrglas]
  override:
    manufacturer: Crystalclear
    finish: glass

Band:
  parents: [WatchComponent, BandHousingInterface]
  labels:
    en: [band, strap, watch band, wristband]
    de: [Armband, Uhrarmband]
  properties:
    material: {type: string}
    colour: {type: string}

LeatherBand:
  parents: [Band]
  labels:
    en: [leather band, leather strap]
    de: [Lederarmband]
  override:
    material: leather
    finish: leather

SteelBand:
  parents: [Band]
  labels:
    en: [steel band, metal band, steel bracelet]
    de: [Stahlarmband, Metallarmband]
  override:
    material: steel
    finish: steel

# A housing becomes a finished wristwatch when the watch is assembled (§7.3.3).
FinishedWristwatch:
  parents: [Object, GraspableEntity, StorableEntity, InspectableEntity]
  labels:
    en: [finished watch, finished wristwatch, assembled watch, finished product]
    de: [fertige Uhr, fertige Armbanduhr, fertiges Produkt]
