# What an inspection looks for (the `aspect` choice of tasks/mrk40/inspect_object.yaml):
# KB instances so that the NLU knows what workers call them in either language.
concepts:
  InspectionAspect:
    labels: {en: [inspection aspect, flaw], de: [Prüfmerkmal, Mangel]}
    doc: A kind of flaw an inspection checks a part for (thesis Fig. 75, gold surfaces and scratches).
instances:
  scratches:
    concepts: [InspectionAspect]
    labels: {en: [scratches, scratch, scratched], de: [Kratzer, zerkratzt]}
  dents:
    concepts: [InspectionAspect]
    labels: {en: [dents, dent, dented], de: [Dellen, Delle, verbeult]}
  cracks:
    concepts: [InspectionAspect]
    labels: {en: [cracks, crack, cracked], de: [Risse, Riss, gesprungen]}
  dust:
    concepts: [InspectionAspect]
    labels: {en: [dust, dusty], de: [Staub, staubig]}
  fingerprints:
    concepts: [InspectionAspect]
    labels: {en: [fingerprints, fingerprint, smudges], de: [Fingerabdrücke, Fingerabdruck]}
