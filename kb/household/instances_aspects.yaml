# What an inspection checks an object for (the `aspect` choice of inspect_object).
clean:
  concepts: [InspectionAspect]
  labels: {en: [clean, dirty, washed], de: [sauber, schmutzig, dreckig, gespült]}
empty:
  concepts: [InspectionAspect]
  labels: {en: [empty, full, filled], de: [leer, voll]}
broken:
  concepts: [InspectionAspect]
  labels: {en: [broken, damaged, cracked], de: [kaputt, beschädigt, gesprungen]}
charged:
  concepts: [InspectionAspect]
  labels: {en: [charged, battery, flat battery], de: [geladen, Akku, aufgeladen]}
