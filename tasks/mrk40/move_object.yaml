id: move_object
description: >
  Move an object to a destination (thesis Fig. 87). Either one robot does everything, or
  robots cooperate with turnovers: loading at A (a stationary grabber, or a mobile grabber that
  drives there in parallel with the transport platform), transport by a robot that can store,
  and unloading at B likewise.
callable: true
nodes:
  - id: start
    type: entry
    parameters:
      - name: object
        type: instance
        concepts: [GraspableEntity]
        ask: {en: "Which object should I move?", de: "Welches Objekt soll ich bewegen?"}
      - name: destination
        type: location
        concepts: [Location]
        ask: {en: "Where should it go?", de: "Wohin soll es gebracht werden?"}
    templates:
      en:
        - "move {object} to {destination}"
        - "move the {object} to the {destination}"
        - "[please] (move|take|carry) [the] {object} to [the] {destination} [please]"
        - "(can|could) you (move|take|carry) [the] {object} to [the] {destination}"
        - "I need [the] {object} (at|on) [the] {destination}"
        - "put [the] {object} (on|at) [the] {destination}"
        - "(transport|bring) [the] {object} over to [the] {destination}"
        - "{object} to {destination}"
        - "get [the] {object} to [the] {destination}"
        - "would you please move [the] {object} to [the] {destination}"
        - "the {object} (needs to|has to|should) go to [the] {destination}"
        - "(relocate|shift|transfer) [the] {object} (to|into) [the] {destination}"
        - "[please] take [the] {object} back to [the] {destination}"
        - "(carry|haul|bring) [the] {object} [over] to [the] {destination}"
        - "I want [the] {object} (moved|taken|brought) to [the] {destination}"
        - "[please] (place|set|drop) [the] {object} (on|at|in) [the] {destination}"
        - "[the] {object} belongs (on|in|at) [the] {destination}"
        - "return [the] {object} to [the] {destination}"
        - "[please] put [the] {object} (back|away) (on|in|at) [the] {destination}"
      de:
        - "bewege {object} zu {destination}"
        - "[bitte] (bring|trag|transportier) [das|den|die] {object} (zum|zur|an den|an die) {destination} [bitte]"
        - "(kannst|könntest) du [das|den|die] {object} (zum|zur) {destination} bringen"
        - "ich brauche [das|den|die] {object} (am|an der|auf dem) {destination}"
        - "stell [das|den|die] {object} (auf den|an den|zum) {destination}"
        - "{object} (zum|zur) {destination}"
        - "schaff [das|den|die] {object} (zum|zur) {destination}"
        - "würdest du bitte [das|den|die] {object} (zum|zur) {destination} bringen"
        - "[das|der|die] {object} (soll|muss) (zum|zur) {destination}"
        - "verschiebe [das|den|die] {object} (zum|zur) {destination}"
        - "(bring|trag|fahr|schaff|räum|leg|stell) [das|den|die] {object} (in die|ins|in den|zum|zur|auf den|an den) {destination}"
        - "(fahr|bring) [das|den|die] {object} zurück (ins|zum|zur|in die) {destination}"
        - "ich möchte [das|den|die] {object} (im|in der|am|an der) {destination} haben"
        - "[das|den|die] {object} bitte (ins|in die|zum|zur) {destination} (bringen|stellen|räumen)"
        - "transportiere [das|den|die] {object} (zum|zur|ins|in die) {destination}"
        - "räum [das|den|die] {object} (weg|zurück) (ins|in die|zum) {destination}"
    next: locate
  - id: locate
    type: compute
    assign:
      - {var: A, value: "location_of(object)"}
    next: found
  - id: found
    type: if
    condition: "A != null"
    then: already_there
    else: lost
  - id: lost
    type: exception
    text: {en: "I cannot find {object}.", de: "Ich kann {object} nicht finden."}
  - id: already_there
    type: if
    condition: "A == destination"
    then: done
    else: how
  - id: how
    type: selector
    next: done
    branches:
      - name: single_robot
        start: s_move_a
        nodes:
          - {id: s_move_a, type: robot, skill: move, location: A, on: {success: s_grab, navigation_error: s_nav, error: s_err}}
          - {id: s_grab, type: robot, skill: grab, location: A, inputs: {object: object}, on: {success: s_store, error: s_err}}
          - {id: s_store, type: robot, skill: store, location: A, inputs: {object: object}, on: {success: s_move_b, error: s_err}}
          - {id: s_move_b, type: robot, skill: move, location: destination, on: {success: s_place, navigation_error: s_nav, error: s_err}}
          - {id: s_place, type: robot, skill: grab, location: destination, inputs: {object: object, mode: "'place'"}, on: {success: s_end, error: s_err}}
          - {id: s_end, type: end}
          - {id: s_nav, type: exception, text: {en: "A robot could not reach its goal. Please check the route.", de: "Ein Roboter kommt nicht ans Ziel. Bitte prüfe den Weg."}}
          - {id: s_err, type: exception, text: {en: "Moving {object} failed.", de: "Das Bewegen von {object} ist fehlgeschlagen."}}
      - name: cooperative
        start: load
        nodes:
          - id: load
            type: selector
            next: unload
            branches:
              - name: stationary_grabber
                start: ls_grab
                nodes:
                  - {id: ls_grab, type: robot, skill: grab, location: A, inputs: {object: object}, on: {success: ls_turn, error: c_err1}}
                  - {id: ls_turn, type: turnover, next: ls_fetch}
                  - {id: ls_fetch, type: robot, skill: move, location: A, on: {success: ls_end, navigation_error: c_nav1, error: c_err1}}
                  - {id: ls_end, type: end}
                  - {id: c_nav1, type: exception, text: {en: "A robot could not reach its goal. Please check the route.", de: "Ein Roboter kommt nicht ans Ziel. Bitte prüfe den Weg."}}
                  - {id: c_err1, type: exception, text: {en: "Loading {object} failed.", de: "Das Aufladen von {object} ist fehlgeschlagen."}}
              - name: mobile_grabber
                start: lm_par
                nodes:
                  - id: lm_par
                    type: parallel
                    continues: transporter
                    next: lm_end
                    branches:
                      - name: grabber
                        start: lg_move
                        nodes:
                          - {id: lg_move, type: robot, skill: move, location: A, on: {success: lg_grab, navigation_error: lg_nav, error: lg_err}}
                          - {id: lg_grab, type: robot, skill: grab, location: A, inputs: {object: object}, on: {success: lg_end, error: lg_err}}
                          - {id: lg_end, type: end}
                          - {id: lg_nav, type: exception, text: {en: "A robot could not reach its goal. Please check the route.", de: "Ein Roboter kommt nicht ans Ziel. Bitte prüfe den Weg."}}
                          - {id: lg_err, type: exception, text: {en: "Loading {object} failed.", de: "Das Aufladen von {object} ist fehlgeschlagen."}}
                      - name: transporter
                        start: lt_move
                        nodes:
                          - {id: lt_move, type: robot, skill: move, location: A, on: {success: lt_end, navigation_error: lt_nav, error: lt_nav}}
                          - {id: lt_end, type: end}
                          - {id: lt_nav, type: exception, text: {en: "The transport robot could not reach {A}.", de: "Der Transportroboter kommt nicht zu {A}."}}
                  - {id: lm_end, type: end}
          - id: unload
            type: selector
            next: c_end
            branches:
              - name: stationary_grabber
                start: us_store
                nodes:
                  - {id: us_store, type: robot, skill: store, location: A, inputs: {object: object}, on: {success: us_move, error: u_err}}
                  - {id: us_move, type: robot, skill: move, location: destination, on: {success: us_turn, navigation_error: u_nav, error: u_err}}
                  - {id: us_turn, type: turnover, next: us_place}
                  - {id: us_place, type: robot, skill: grab, location: destination, inputs: {object: object, mode: "'place'"}, on: {success: us_end, error: u_err}}
                  - {id: us_end, type: end}
                  - {id: u_nav, type: exception, text: {en: "A robot could not reach its goal. Please check the route.", de: "Ein Roboter kommt nicht ans Ziel. Bitte prüfe den Weg."}}
                  - {id: u_err, type: exception, text: {en: "Unloading {object} failed.", de: "Das Abladen von {object} ist fehlgeschlagen."}}
              - name: mobile_grabber
                start: um_store
                nodes:
                  - {id: um_store, type: robot, skill: store, location: A, inputs: {object: object}, on: {success: um_par, error: um_err}}
                  - id: um_par
                    type: parallel
                    inherits: transporter
                    continues: unloader
                    next: um_place
                    branches:
                      - name: transporter
                        start: ut_move
                        nodes:
                          - {id: ut_move, type: robot, skill: move, location: destination, on: {success: ut_end, navigation_error: ut_err, error: ut_err}}
                          - {id: ut_end, type: end}
                          - {id: ut_err, type: exception, text: {en: "The transport robot could not reach {destination}.", de: "Der Transportroboter kommt nicht zu {destination}."}}
                      - name: unloader
                        start: uu_move
                        nodes:
                          - {id: uu_move, type: robot, skill: move, location: destination, on: {success: uu_end, navigation_error: uu_err, error: uu_err}}
                          - {id: uu_end, type: end}
                          - {id: uu_err, type: exception, text: {en: "The unloading robot could not reach {destination}.", de: "Der Entladeroboter kommt nicht zu {destination}."}}
                  - {id: um_place, type: robot, skill: grab, location: destination, inputs: {object: object, mode: "'place'"}, on: {success: um_end, error: um_err}}
                  - {id: um_end, type: end}
                  - {id: um_err, type: exception, text: {en: "Unloading {object} failed.", de: "Das Abladen von {object} ist fehlgeschlagen."}}
          - {id: c_end, type: end}
  - {id: done, type: end}
