id: go_to
description: Send a robot to a room or a place.
callable: true
nodes:
  - id: start
    type: entry
    parameters:
      - name: destination
        type: location
        concepts: [Location]
        ask: {en: "Where should I go?", de: "Wohin soll ich fahren?"}
    templates:
      en:
        - "go to {destination}"
        - "[please] (go|drive|move|come) (to|into) the {destination} [please]"
        - "(can|could|would) you (go|drive|come) (to|into) the {destination}"
        - "come to the {destination}"
        - "go (over|back) to the {destination}"
        - "wait (in|at|by) the {destination}"
        - "[please] head to the {destination}"
        - "I'm in the {destination} come here"
      de:
        - "geh zu {destination}"
        - "[bitte] (geh|fahr|komm) (in den|in die|ins|zum|zur|an den|an die) {destination} [bitte]"
        - "(kannst|könntest|würdest) du (in den|in die|ins|zum|zur) {destination} (fahren|gehen|kommen)"
        - "komm [mal] (in den|in die|ins|zum|zur) {destination}"
        - "fahr [zurück] (in den|in die|ins|zum|zur) {destination}"
        - "warte (im|in der|am|an der|beim|bei der) {destination}"
        - "ich bin (im|in der) {destination} komm her"
    next: go
  - {id: go, type: robot, skill: move, location: destination, on: {success: arrived, navigation_error: stuck, error: stuck}}
  - id: stuck
    type: exception
    text: {en: "I could not get to the {destination}.", de: "Ich komme nicht zu {destination}."}
  - id: arrived
    type: say
    text: {en: "I am at the {destination}.", de: "Ich bin bei {destination}."}
    next: done
  - {id: done, type: end}
