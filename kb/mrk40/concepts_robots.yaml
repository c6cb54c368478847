# MRK4.0 robot models (thesis §4.3, §7.3.2, Figs. 50/79, Table 4).
# A robot concept gains skills by inheriting skill concepts; `skills:` says
# where (capability: all | location/zone | [locations]). Instances may narrow
# it; a skill without locations anywhere is usable at the robot's location.
# Table 4 wins over Fig. 50: the UR arm has no `screw` skill here.

MrkRobot:
  parents: [Robot]
  properties:
    vendor: {type: string}
    # Seconds per high-level command, by capability (move: distance / speed).
    skill_durations_s: {type: object}

MobileRobot:
  parents: [MrkRobot]
  properties:
    speed_mps: {type: number, unit: m/s}

ArmRobot:
  parents: [MrkRobot]
  properties:
    # metal | textile (gentle, needed for gold finish, see GoldFinish)
    gripper: {type: string}
    payload_g: {type: number, unit: g}

CarrierRobot:
  parents: [MrkRobot]
  properties:
    storage_capacity: {type: integer}
    carry_limit_g: {type: number, unit: g}

MiR200:
  parents: [MobileRobot, MoveSkill]
  override: {vendor: Mobile Industrial Robots, speed_mps: 1.1}
  skills: {move: all}

URArm:
  parents: [ArmRobot, GrabSkill]
  override: {vendor: Universal Robots, gripper: metal, payload_g: 3000}

# Fig. 79: MiR 200 + UR arm + a table to put things on: the composition gains
# `store`, and the arm can grab wherever the platform goes.
MobiPick:
  parents: [MiR200, URArm, CarrierRobot, StoreSkill]
  override: {vendor: DFKI, gripper: textile, storage_capacity: 3, carry_limit_g: 3000}
  skills: {grab: all, store: all}
  labels: {en: [MobiPick], de: [MobiPick]}

MiRToolbox:
  parents: [MiR200, CarrierRobot, StoreSkill]
  override: {vendor: DFKI, storage_capacity: 6, carry_limit_g: 20000}
  skills: {store: all}
  labels: {en: [MiR with toolbox, MiR], de: [MiR mit Werkzeugkiste]}

YuMi:
  parents: [MrkRobot, GlueSkill, InspectSkill]
  override: {vendor: ABB}
  labels: {en: [YuMi], de: [YuMi]}

Mavic2:
  parents: [MobileRobot, ArmRobot, CarrierRobot, GrabSkill, MoveSkill, StoreSkill]
  doc: Transports small, light objects quickly inside its flight zone.
  override: {vendor: DJI, speed_mps: 4.0, gripper: metal, payload_g: 100, storage_capacity: 1, carry_limit_g: 100}
  labels: {en: [drone, Mavic], de: [Drohne]}

Sawyer:
  parents: [ArmRobot, GrabSkill]
  override: {vendor: Rethink Robotics, gripper: metal, payload_g: 4000}
  labels: {en: [Sawyer], de: [Sawyer]}

KukaArm:
  parents: [MrkRobot, InspectSkill]
  override: {vendor: KUKA}
  labels: {en: [Kuka], de: [Kuka]}

Baxter:
  parents: [ArmRobot, GrabSkill]
  override: {vendor: Rethink Robotics, gripper: textile, payload_g: 2200}

MobilityBase:
  parents: [MobileRobot, MoveSkill]
  override: {vendor: Dataspeed, speed_mps: 0.8}

BaxterMobile:
  parents: [Baxter, MobilityBase]
  # Both parents set `vendor`: the composition must say which one it is.
  override: {vendor: Rethink Robotics / Dataspeed}
  skills: {grab: all, move: all}
  labels: {en: [Baxter, Baxter with mobility base], de: [Baxter]}
