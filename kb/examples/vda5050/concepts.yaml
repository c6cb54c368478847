# VDA 5050 vehicles (AGVs, AMRs) driven by `skillmesh service vda5050` over MQTT.
# The adapter serves every instance of Vda5050Vehicle; the properties are documented in
# services/adapters/vda5050/README.md.

Vda5050Vehicle:
  parents: [Robot, MoveSkill, GrabSkill, StoreSkill, PlaceSkill]
  properties:
    vda_manufacturer: {type: string}       # header `manufacturer`, topic level
    vda_serial_number: {type: string}      # header `serialNumber`, topic level
    vda_interface_name: {type: string, default: uagv}
    vda_version: {type: string, default: "2.0.0"}   # 2.0.0 | 2.1.0 (topics: v2)
    vda_broker: {type: string}             # mqtt://host:port; default: the adapter's broker
    vda_map_id: {type: string, default: local}
    vda_load_type: {type: string, default: EPAL}
    vda_state_timeout_s: {type: number, unit: s}
    vda_skill_actions: {type: object}      # skill -> actionType, e.g. {inspect: scanBarcode}
    vda_quirks: {type: list, items: string}
    vda_min_battery_pct: {type: number}
    speed_mps: {type: number, unit: m/s}
    skill_durations_s: {type: object}
  skills: {move: all, grab: all, store: all, place: all}
  labels: {en: [AMR, AGV, transport vehicle], de: [FTF, Transportfahrzeug]}

# The virtual AGV of vda-5050-lib 1.4.0 (the tests' third-party vehicle): it reads the
# instant-action array under the 1.1 name, and picks/drops EPAL pallets at `floor…` stations.
VirtualAgv:
  parents: [Vda5050Vehicle]
  override: {vda_quirks: [instantActions-key], speed_mps: 2, skill_durations_s: {grab: 6, store: 6, place: 6}}
  labels: {en: [virtual AGV], de: [virtuelles FTF]}

Pallet:
  parents: [Object, GraspableEntity, StorableEntity]
  properties:
    weight_g: {type: number, unit: g}
  labels: {en: [pallet, EPAL pallet], de: [Palette]}
