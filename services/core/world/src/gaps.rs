//! What a KB lacks for its robots to be planned for: facts the checks of the file format
//! cannot demand (a KB may leave them out on purpose) but without which every plan that
//! needs them is refused. `kb check` reports them as warnings, naming instance and property.

use skillmesh_ontology::KnowledgeBase;

/// One missing fact, worded for the author of the KB.
pub fn planning_gaps(kb: &KnowledgeBase) -> Vec<String> {
    let mut out = vec![];
    let robots = kb.robots();
    let mut mobile = false;
    for r in &robots {
        let located = kb.value(r, "location").is_ok_and(|v| v.is_string());
        if !located {
            out.push(format!(
                "robot `{r}`: no `location` — it cannot be planned for until its adapter reports one"
            ));
        }
        mobile |= kb
            .skillset(r)
            .is_ok_and(|s| s.locations("move").is_some_and(|l| !l.is_empty()));
    }
    if mobile {
        for place in kb.instances_of("Location") {
            let has = |k: &str| kb.value(&place, k).is_ok_and(|v| v.is_number());
            if !(has("x") && has("y")) {
                out.push(format!(
                    "place `{place}`: no numeric `x`/`y` — a mobile robot cannot estimate a trip there, so every plan that goes there is refused (set `x` and `y` in metres)"
                ));
            }
        }
    }
    out
}
