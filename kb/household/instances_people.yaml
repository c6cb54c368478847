# The family. `location` is the room someone is in now (a live KB change moves them).
anna:
  concepts: [Person]
  labels: {en: [Anna, my daughter, the girl], de: [Anna, meine Tochter]}
  properties: {first_name: Anna, role: daughter, location: kids_room}
ben:
  concepts: [Person]
  labels: {en: [Ben, my son, the boy], de: [Ben, mein Sohn]}
  properties: {first_name: Ben, role: son, location: living_room}
mama:
  concepts: [Person]
  labels: {en: [Mama, mum, mom, mummy, Julia], de: [Mama, Mutti, Julia]}
  properties: {first_name: Julia, role: mother, location: home_office}
papa:
  concepts: [Person]
  labels: {en: [Papa, dad, daddy, Peter], de: [Papa, Vati, Peter]}
  properties: {first_name: Peter, role: father, location: garage}
grandpa:
  concepts: [Person]
  labels: {en: [grandpa, granddad, grandfather, Karl], de: [Opa, Großvater, Karl]}
  properties: {first_name: Karl, role: grandfather, location: living_room}
grandma:
  concepts: [Person]
  labels: {en: [grandma, granny, grandmother, Erna], de: [Oma, Großmutter, Erna]}
  properties: {first_name: Erna, role: grandmother, location: kitchen}
