# Household world: a flat with a service robot at home. Object, place, device and
# person concepts. Built in (not written here): Object/ObjectEntity, LocationEntity,
# Location, Zone, Robot, RobotSkill + MoveSkill..EngraveSkill, GraspableEntity,
# StorableEntity, InspectableEntity, ... (see kb/README.md).

# --- Places ---------------------------------------------------------------------
Room:
  parents: [Location]
  doc: A room of the flat; x/y is roughly its middle.
  labels: {en: [room], de: [Zimmer, Raum]}

Furniture:
  parents: [Location]
  doc: A piece of furniture things can be put on or in; a place of its own with x/y.
  properties:
    room: {type: ref, concept: Room}
  labels: {en: [furniture, place], de: [Möbel, Platz]}

# --- Things that can be carried ----------------------------------------------------
HouseholdItem:
  parents: [Object, GraspableEntity, StorableEntity, InspectableEntity]
  doc: Anything small enough for the robot to pick up, carry and look at.
  properties:
    weight_g: {type: number, unit: g}
    material: {type: string}
    owner: {type: ref, concept: Person}
  labels: {en: [thing, object, item], de: [Ding, Gegenstand, Sache]}

Dishware:
  parents: [HouseholdItem]
  properties:
    clean: {type: bool, default: true}
    empty: {type: bool, default: true}
  labels: {en: [dishes, crockery], de: [Geschirr]}

Cup:
  parents: [Dishware]
  override: {material: ceramic}
  labels: {en: [cup, teacup], de: [Tasse]}
Mug:
  parents: [Dishware]
  override: {material: ceramic}
  labels: {en: [mug], de: [Becher, Kaffeebecher]}
DrinkingGlass:
  parents: [Dishware]
  override: {material: glass}
  labels: {en: [glass, drinking glass], de: [Glas, Trinkglas]}
Plate:
  parents: [Dishware]
  override: {material: ceramic}
  labels: {en: [plate], de: [Teller]}
Bowl:
  parents: [Dishware]
  override: {material: ceramic}
  labels: {en: [bowl], de: [Schüssel, Schale]}
Cutlery:
  parents: [Dishware]
  override: {material: steel}
  labels: {en: [cutlery], de: [Besteck]}

Bottle:
  parents: [HouseholdItem]
  properties:
    empty: {type: bool, default: false}
  labels: {en: [bottle], de: [Flasche]}

Food:
  parents: [HouseholdItem]
  labels: {en: [food], de: [Essen, Lebensmittel]}
Fruit:
  parents: [Food]
  labels: {en: [fruit, piece of fruit], de: [Obst, Frucht]}
Drink:
  parents: [Food]
  labels: {en: [drink], de: [Getränk]}

Box:
  parents: [HouseholdItem]
  labels: {en: [box], de: [Schachtel, Kiste, Karton]}
Book:
  parents: [HouseholdItem]
  override: {material: paper}
  labels: {en: [book], de: [Buch]}
Medicine:
  parents: [HouseholdItem]
  labels: {en: [medicine, pills, medication], de: [Medikament, Tabletten, Medizin]}
Electronics:
  parents: [HouseholdItem]
  labels: {en: [gadget], de: [Gerät]}
Tool:
  parents: [HouseholdItem]
  labels: {en: [tool], de: [Werkzeug]}
Toy:
  parents: [HouseholdItem]
  labels: {en: [toy], de: [Spielzeug]}
Textile:
  parents: [HouseholdItem]
  override: {material: cotton}
  labels: {en: [textile], de: [Textil]}

# --- Things the robot can switch on and off ------------------------------------------
SwitchableEntity:
  doc: "Marker, like GraspableEntity for grab: the switch_on/switch_off skills apply."
  properties:
    power: {type: string, default: "off"}
  # Without labels the dialogue says „switchable entity“ in German too.
  labels: {en: [switchable device], de: [schaltbares Gerät]}

Device:
  parents: [Object, SwitchableEntity]
  properties:
    weight_g: {type: number, unit: g}
  labels: {en: [device, appliance], de: [Gerät, Haushaltsgerät]}

Lamp:
  parents: [Device]
  labels: {en: [lamp, light], de: [Lampe, Licht]}

# A ceiling light is a fixture in a room. (Written first as parents [Location, Lamp] — a
# place of its own AND a device: the dialogue then refuses it for switch_on, "is a location,
# not a switchable entity". Only `hallway_light` keeps that shape, as the known case.)
CeilingLight:
  parents: [Lamp]
  properties:
    fixture: {type: bool, default: true}
  labels: {en: [ceiling light, ceiling lamp], de: [Deckenlampe, Deckenleuchte, Deckenlicht]}

# --- Things the robot can open and close -----------------------------------------------
OpenableEntity:
  doc: Marker for the open/close skills.
  properties:
    open_state: {type: string, default: closed}
  labels: {en: [thing that opens], de: [etwas zum Öffnen]}

Openable:
  parents: [Object, OpenableEntity]
Door:
  parents: [Openable]
  labels: {en: [door], de: [Tür]}
Window:
  parents: [Openable]
  labels: {en: [window], de: [Fenster]}
Drawer:
  parents: [Openable]
  labels: {en: [drawer], de: [Schublade, Schubfach]}
Curtain:
  parents: [Openable]
  labels: {en: [curtains, curtain, blinds], de: [Vorhang, Vorhänge, Gardinen, Rollo]}

# A fridge or dishwasher is a place (things are put in it); what opens, closes and is
# switched is a separate instance, the appliance at that place. (One instance that is both
# Furniture and Openable is refused by the dialogue: "The fridge is a location, not an
# openable entity", and the planner and executor disagree where things in it are.)
Appliance:
  parents: [Device, Openable]
  labels: {en: [appliance], de: [Haushaltsgerät]}

# --- People --------------------------------------------------------------------------
Person:
  parents: [LocationEntity]
  doc: Someone living in the flat; `location` is the room they are in.
  properties:
    first_name: {type: string}
    role: {type: string}
  labels: {en: [person, someone], de: [Person, jemand]}

# --- Inspection aspects ------------------------------------------------------------------
InspectionAspect:
  labels: {en: [aspect], de: [Merkmal]}
  doc: What an inspection checks (clean, empty, broken ...).
