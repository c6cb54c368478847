# The two screw instances of Figs. 42/43 (ABox). `torque` is declared by no
# concept: an instance-only property (Fig. 51).
WScrew_M6:
  concepts: [Wood_screw]
  labels:
    en: ["wood screw M6", "M6 wood screw"]
    de: ["Holzschraube M6"]
  properties:
    location: bench
    dimension: M6
    head: Torx
    torque: 10Nm

MScrew_4mm:
  concepts: [Metal_screw]
  labels:
    en: ["metal screw 4mm", "4 mm metal screw"]
    de: ["Metallschraube 4mm"]
  properties:
    magnetic: true
    location: box4
    dimension: 4mm
    head: Torx
    torque: 8Nm
