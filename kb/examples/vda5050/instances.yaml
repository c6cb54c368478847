# Three stations as VDA 5050 nodes (one map, `local`) and two virtual AMRs.
storage:
  concepts: [Location]
  labels: {en: [storage], de: [Lager]}
  properties: {x: 0.0, y: 0.0, vda_node_id: n_storage, vda_station_type: floor}
workbench:
  concepts: [Location]
  labels: {en: [workbench], de: [Werkbank]}
  properties: {x: 0.0, y: 5.0, vda_node_id: n_workbench, vda_station_type: floor}
shipping:
  concepts: [Location]
  labels: {en: [shipping], de: [Versand]}
  properties: {x: 12.0, y: 2.5, vda_node_id: n_shipping, vda_station_type: floor_shipping}

amr_1:
  concepts: [VirtualAgv]
  labels: {en: [AMR one], de: [FTF eins]}
  properties:
    location: storage
    vda_manufacturer: skillmesh-sim
    vda_serial_number: amr-0001
amr_2:
  concepts: [VirtualAgv]
  labels: {en: [AMR two], de: [FTF zwei]}
  properties:
    location: shipping
    vda_manufacturer: skillmesh-sim
    vda_serial_number: amr-0002

pallet_1:
  concepts: [Pallet]
  labels: {en: [pallet one], de: [Palette eins]}
  properties: {location: storage, weight_g: 25000}
