//! The system concepts every KB has without writing them in YAML (§4.1, §4.3, §4.4).

use serde_json::Value;
use skillmesh_proto::kb::{ConceptDef, PropertyDecl, ValueType};
use std::collections::BTreeSet;
use std::sync::OnceLock;

pub const LOCATION_ENTITY: &str = "LocationEntity";
pub const OBJECT_ENTITY: &str = "ObjectEntity";
pub const LOCATION: &str = "Location";
pub const ZONE: &str = "Zone";
pub const ROBOT: &str = "Robot";
pub const ROBOT_SKILL: &str = "RobotSkill";
pub const INTERFACE: &str = "Interface";

/// The property every `LocationEntity` has: where it is (a `Location`, or an
/// entity that carries it, such as a robot's storage).
pub const LOCATION_PROPERTY: &str = "location";
/// Coordinates of a `Location` in metres (for distances and travel time).
pub const X: &str = "x";
pub const Y: &str = "y";
/// A `Zone` lists locations, so a skill can be granted "in the drone's zone".
pub const ZONE_LOCATIONS: &str = "locations";

/// Alternative names: the thesis writes both `Object` (Fig. 43) and
/// `ObjectEntity` (`Ship(x) where x is ObjectEntity`). `ObjectEntity` is the concept.
pub fn canonical(name: &str) -> &str {
    match name {
        "Object" => OBJECT_ENTITY,
        other => other,
    }
}

/// The thirteen capabilities of §4.3; each has a skill concept `<Capital>Skill`.
pub const CAPABILITIES: [&str; 13] = [
    "move",
    "grab",
    "store",
    "place",
    "paint",
    "glue",
    "inspect",
    "magnetize",
    "press",
    "drill",
    "screw",
    "cut",
    "engrave",
];

/// Entities a robot may manipulate in a way (§4.4): inheriting one says it is possible.
pub const MANIPULATION_CONCEPTS: [&str; 7] = [
    "GraspableEntity",
    "StorableEntity",
    "ScrewableEntity",
    "GlueableEntity",
    "MagneticEntity",
    "PaintableEntity",
    "InspectableEntity",
];

/// `move` → `MoveSkill`.
pub fn skill_concept_name(capability: &str) -> String {
    let mut c = capability.chars();
    match c.next() {
        Some(first) => format!("{}{}Skill", first.to_uppercase(), c.as_str()),
        None => "Skill".into(),
    }
}

/// `WeldSkill` → `weld`: the capability of a skill concept that does not name one.
pub fn derived_capability(concept: &str) -> Option<String> {
    let stem = concept.strip_suffix("Skill")?;
    let mut c = stem.chars();
    let first = c.next()?;
    Some(format!("{}{}", first.to_lowercase(), c.as_str()))
}

fn decl(value_type: ValueType, concept: Option<&str>, unit: Option<&str>) -> PropertyDecl {
    PropertyDecl {
        value_type,
        items: None,
        concept: concept.map(str::to_string),
        default: Value::Null,
        unit: unit.map(str::to_string),
    }
}

fn concept(name: &str, parents: &[&str], doc: &str) -> ConceptDef {
    ConceptDef {
        name: name.into(),
        parents: parents.iter().map(|p| p.to_string()).collect(),
        doc: Some(doc.into()),
        ..Default::default()
    }
}

/// All built-in concepts, in dependency order.
pub fn concepts() -> Vec<ConceptDef> {
    let mut out = Vec::new();
    let mut le = concept(LOCATION_ENTITY, &[], "Anything that is somewhere.");
    le.properties
        .insert(LOCATION_PROPERTY.into(), decl(ValueType::Ref, None, None));
    out.push(le);
    out.push(concept(
        OBJECT_ENTITY,
        &[LOCATION_ENTITY],
        "A physical object (alias `Object`).",
    ));
    let mut loc = concept(
        LOCATION,
        &[],
        "A place where skills are used; x/y in metres.",
    );
    loc.properties
        .insert(X.into(), decl(ValueType::Number, None, Some("m")));
    loc.properties
        .insert(Y.into(), decl(ValueType::Number, None, Some("m")));
    out.push(loc);
    let mut zone = concept(
        ZONE,
        &[],
        "A named set of locations (e.g. a drone's flight zone).",
    );
    zone.properties.insert(
        ZONE_LOCATIONS.into(),
        PropertyDecl {
            value_type: ValueType::List,
            items: Some(ValueType::Ref),
            concept: Some(LOCATION.into()),
            default: Value::Array(vec![]),
            unit: None,
        },
    );
    out.push(zone);
    let mut robot = concept(
        ROBOT,
        &[LOCATION_ENTITY],
        "A robot; its skills come from inherited skill concepts.",
    );
    robot.properties.insert(
        "in_service".into(),
        PropertyDecl {
            value_type: ValueType::Bool,
            default: Value::Bool(true),
            ..Default::default()
        },
    );
    out.push(robot);
    out.push(concept(
        ROBOT_SKILL,
        &[],
        "Root of the skill concepts; one sub-concept per capability.",
    ));
    for cap in CAPABILITIES {
        let mut c = concept(&skill_concept_name(cap), &[ROBOT_SKILL], "A robot skill.");
        c.capability = Some(cap.into());
        out.push(c);
    }
    for m in MANIPULATION_CONCEPTS {
        out.push(concept(m, &[], "Marks what a robot may do with an object."));
    }
    out.push(concept(
        INTERFACE,
        &[],
        "Root of interface concepts: parts sharing one fit when its properties compare as required.",
    ));
    out
}

/// Names of the built-in concepts.
pub fn names() -> &'static BTreeSet<String> {
    static NAMES: OnceLock<BTreeSet<String>> = OnceLock::new();
    NAMES.get_or_init(|| concepts().into_iter().map(|c| c.name).collect())
}
