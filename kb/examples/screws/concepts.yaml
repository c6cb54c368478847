# The screw example of thesis Figs. 42/43/51 (concepts, TBox).
# Object and ScrewableEntity/MagneticEntity are built in (Object = ObjectEntity).
Screw:
  parents: [Object]
  properties:
    dimension: null
    head: null
    type: null

Cube:
  parents: [Object]
  properties:
    dimension: null

# Fig. 43 writes "Wood screw" here and "Wood_screw" in instances.yaml; names
# may not contain spaces, so both are Wood_screw.
Wood_screw:
  parents: [Screw]
  override:
    type: wood

# Fig. 51 adds MagneticEntity: only the metal screw can be lifted by a magnet.
Metal_screw:
  parents: [Screw, ScrewableEntity, MagneticEntity]
  properties:
    magnetic: null
  override:
    type: metal
