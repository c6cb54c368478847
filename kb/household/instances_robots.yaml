# The two robots of the flat.
robi:
  concepts: [ServiceManipulator]
  labels: {en: [Robi, the robot], de: [Robi, der Roboter]}
  properties:
    location: charging_station
    in_service: true
    skill_durations_s: {grab: 8, store: 4, place: 6, inspect: 5, open: 6, close: 5, switch_on: 3, switch_off: 3, follow: 30, look: 6}
kiwi:
  concepts: [CameraRover]
  labels: {en: [Kiwi, the little robot], de: [Kiwi, der kleine Roboter]}
  properties:
    location: living_room
    in_service: true
    skill_durations_s: {inspect: 4, look: 4, follow: 30, switch_on: 2, switch_off: 2}
