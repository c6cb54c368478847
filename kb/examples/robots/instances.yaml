location_1: {concepts: [Location], properties: {x: 0, y: 0}}
location_2: {concepts: [Location], properties: {x: 4, y: 0}}
location_3: {concepts: [Location], properties: {x: 4, y: 3}}
mir_1:
  concepts: [MiR_200]
  labels: {en: [MiR], de: [MiR]}
  properties: {location: location_1}
mobipick_1:
  concepts: [MobiPick]
  labels: {en: [MobiPick], de: [MobiPick]}
  properties: {location: location_2}
