# The MRK4.0 factory (kb/mrk40, linked in here file by file) with two VDA 5050 AMRs beside
# its simulated robots; the VDA 5050 concepts are kb/examples/vda5050/concepts.yaml (linked
# as concepts_vda5050.yaml). `skillmesh up --kb kb/examples/vda5050-mrk40` starts the
# simulated adapters for the MRK4.0 robots and `skillmesh service vda5050` for the AMRs.
# The AMRs carry EPAL pallets, which no MRK4.0 robot can lift (payloads of 100 g to 20 kg),
# so moving a pallet is their job. The stations are VDA 5050 nodes by their x/y (node id =
# location id, map `local`).
#
# Two virtual AMRs (vda-5050-lib's virtual AGV, manufacturer skillmesh-sim) and a pallet
# of parts for the workbench.
amr_1:
  concepts: [VirtualAgv]
  labels: {en: [AMR one, first AMR], de: [FTF eins]}
  properties:
    location: storage
    in_service: true
    vda_manufacturer: skillmesh-sim
    vda_serial_number: amr-0001
amr_2:
  concepts: [VirtualAgv]
  labels: {en: [AMR two, second AMR], de: [FTF zwei]}
  properties:
    location: shipping
    in_service: true
    vda_manufacturer: skillmesh-sim
    vda_serial_number: amr-0002

pallet_1:
  concepts: [Pallet]
  labels: {en: [pallet one, the pallet of parts], de: [Palette eins]}
  properties: {location: storage, weight_g: 25000}
