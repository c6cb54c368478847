# Household robots and their skills. Properties the simulated adapter reads
# (services/adapters/sim-robots/src/props.rs): speed_mps, skill_durations_s,
# gripper, payload_g, storage_capacity, carry_limit_g; objects: weight_g.

OpenSkill:
  parents: [RobotSkill]
  capability: open
CloseSkill:
  parents: [RobotSkill]
  capability: close
SwitchOnSkill:
  parents: [RobotSkill]
  capability: switch_on
SwitchOffSkill:
  parents: [RobotSkill]
  capability: switch_off
FollowSkill:
  parents: [RobotSkill]
  capability: follow
LookSkill:
  parents: [RobotSkill]
  capability: look
  doc: Look around at a place with the camera for an object.

HomeRobot:
  parents: [Robot]
  properties:
    vendor: {type: string}
    speed_mps: {type: number, unit: m/s}
    skill_durations_s: {type: object}
    gripper: {type: string}
    payload_g: {type: number, unit: g}
    storage_capacity: {type: integer}
    carry_limit_g: {type: number, unit: g}

# A mobile manipulator: base, one arm, a tray to carry things on, a head camera.
ServiceManipulator:
  parents: [HomeRobot, MoveSkill, GrabSkill, StoreSkill, InspectSkill, OpenSkill, CloseSkill,
            SwitchOnSkill, SwitchOffSkill, FollowSkill, LookSkill]
  override: {vendor: PAL Robotics, speed_mps: 0.6, gripper: soft, payload_g: 3000, storage_capacity: 3, carry_limit_g: 5000}
  skills: {move: all, grab: all, store: all, inspect: all, open: all, close: all, switch_on: all, switch_off: all, follow: all, look: all}
  labels: {en: [service robot, home robot, robot], de: [Serviceroboter, Haushaltsroboter, Roboter]}

# A small camera robot without an arm: drives, looks, follows, and switches
# smart-home devices over the home network.
CameraRover:
  parents: [HomeRobot, MoveSkill, InspectSkill, LookSkill, FollowSkill, SwitchOnSkill, SwitchOffSkill]
  override: {vendor: HomeBots, speed_mps: 1.0}
  skills: {move: all, inspect: all, look: all, follow: all, switch_on: all, switch_off: all}
  labels: {en: [little robot, small robot, rover], de: [kleiner Roboter, Rover]}
