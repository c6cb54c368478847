id: put_object
description: Put (place) an object on or in a place, or take it to a room.
callable: true
nodes:
  - id: start
    type: entry
    parameters:
      - name: object
        type: instance
        concepts: [GraspableEntity]
        ask: {en: "What should I put away?", de: "Was soll ich wegräumen?"}
      - name: destination
        type: location
        concepts: [Location]
        ask: {en: "Where should I put it?", de: "Wohin soll ich es stellen?"}
    templates:
      en:
        - "put {object} on {destination}"
        - "[please] (put|place|set|lay) [the|a|an|my] {object} (on|onto|in|into|at|by) the {destination} [please]"
        - "(can|could|would) you (put|place) [the|a|an|my] {object} (on|in|at) the {destination}"
        - "[please] put [the|my] {object} (back|away) (on|in|into) the {destination}"
        - "(take|carry|move) [the|a|an|my] {object} (to|into) the {destination}"
        - "the {object} (belongs|goes) (on|in|into) the {destination}"
        - "[please] clear [the|my] {object} (to|into|onto) the {destination}"
        - "{object} (on|in|into) the {destination} [please]"
      de:
        - "stell {object} auf {destination}"
        - "[bitte] (stell|leg|setz|tu) [das|den|die|ein|eine|einen|mein|meine|meinen] {object} (auf den|auf die|auf das|in den|in die|in das|ins|an den|an die|zum|zur|neben den|neben die) {destination} [bitte]"
        - "(kannst|könntest|würdest) du [das|den|die|mein|meine|meinen] {object} (auf den|auf die|in den|in die|ins|zum|zur) {destination} (stellen|legen|bringen|räumen)"
        - "räum [das|den|die|mein|meine|meinen] {object} (in den|in die|ins|auf den|auf die|zurück in den|zurück in die|zurück ins) {destination}"
        - "(bring|trag) [das|den|die|mein|meine|meinen] {object} (in den|in die|ins|zum|zur|auf den|auf die) {destination}"
        - "[das|der|die] {object} gehört (in den|in die|ins|auf den|auf die|auf das) {destination}"
        - "[das|den|die] {object} (in den|in die|ins|auf den|auf die) {destination} [bitte]"
    next: fetch
  - id: fetch
    type: call
    task: move_object
    args: {object: object, destination: destination}
    on_exception: failed
    exception_var: problem
    next: placed
  - id: failed
    type: say
    text: {en: "I could not put {object} there: {problem}", de: "Ich konnte {object} nicht dorthin stellen: {problem}"}
    next: done
  - id: placed
    type: say
    text: {en: "{object} is on the {destination} now.", de: "{object} ist jetzt bei {destination}."}
    next: done
  - {id: done, type: end}
