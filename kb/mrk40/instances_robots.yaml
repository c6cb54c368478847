# The seven MRK4.0 robots (thesis §7.3.2, Table 4). Their current location,
# service state, and what the simulated adapters check: gripper, payload,
# storage capacity and carry limit, speed, per-command durations.

mobipick_1:
  concepts: [MobiPick]
  labels: {en: [MobiPick], de: [MobiPick]}
  properties:
    location: workbench
    in_service: true
    skill_durations_s: {grab: 12, store: 6, place: 10}

yumi_1:
  concepts: [YuMi]
  labels: {en: [YuMi], de: [YuMi]}
  skills: {glue: [yumi_cell], inspect: [yumi_cell]}
  properties:
    location: yumi_cell
    in_service: true
    camera: true
    skill_durations_s: {glue: 40, inspect: 20}

mavic_1:
  concepts: [Mavic2]
  labels: {en: [Mavic, drone, the drone], de: [Drohne, Mavic]}
  skills: {grab: drone_zone, move: drone_zone, store: drone_zone}
  properties:
    location: storage
    in_service: true
    skill_durations_s: {grab: 15, store: 4}

# Stationary: no `skills:` here, so grab is usable where Sawyer stands.
sawyer_1:
  concepts: [Sawyer]
  labels: {en: [Sawyer], de: [Sawyer]}
  properties:
    location: shipping
    in_service: true
    skill_durations_s: {grab: 8}

kuka_1:
  concepts: [KukaArm]
  labels: {en: [Kuka], de: [Kuka]}
  skills: {inspect: [kuka_cell]}
  properties:
    location: kuka_cell
    in_service: true
    camera: true
    skill_durations_s: {inspect: 25}

mir_toolbox_1:
  concepts: [MiRToolbox]
  labels: {en: [MiR with toolbox, MiR, toolbox robot], de: [MiR mit Werkzeugkiste, MiR]}
  properties:
    location: storage
    in_service: true
    skill_durations_s: {store: 3}

baxter_1:
  concepts: [BaxterMobile]
  labels: {en: [Baxter], de: [Baxter]}
  properties:
    location: storage
    in_service: true
    skill_durations_s: {grab: 10}
