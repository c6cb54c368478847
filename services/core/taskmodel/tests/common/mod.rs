//! A small in-memory KB implementing `KbView` for tests.
#![allow(dead_code)]

use serde_json::{json, Value};
use skillmesh_taskmodel::kb::KbView;
use std::collections::{BTreeMap, BTreeSet};

#[derive(Clone, Default)]
pub struct FakeKb {
    /// concept → parents
    pub concepts: BTreeMap<String, Vec<String>>,
    /// instance → (concepts, properties)
    pub instances: BTreeMap<String, (Vec<String>, BTreeMap<String, Value>)>,
}

impl FakeKb {
    pub fn concept(mut self, name: &str, parents: &[&str]) -> Self {
        self.concepts
            .insert(name.into(), parents.iter().map(|s| s.to_string()).collect());
        self
    }
    pub fn instance(mut self, id: &str, concepts: &[&str], props: Value) -> Self {
        let props = props
            .as_object()
            .cloned()
            .unwrap_or_default()
            .into_iter()
            .collect();
        self.instances.insert(
            id.into(),
            (concepts.iter().map(|s| s.to_string()).collect(), props),
        );
        self
    }
    fn ancestors(&self, c: &str, out: &mut BTreeSet<String>) {
        if out.insert(c.to_string()) {
            for p in self.concepts.get(c).into_iter().flatten() {
                self.ancestors(p, out);
            }
        }
    }
}

impl KbView for FakeKb {
    fn concept_exists(&self, c: &str) -> bool {
        self.concepts.contains_key(c)
    }
    fn instance_exists(&self, id: &str) -> bool {
        self.instances.contains_key(id)
    }
    fn isa(&self, id: &str, concept: &str) -> bool {
        let Some((cs, _)) = self.instances.get(id) else {
            return false;
        };
        let mut all = BTreeSet::new();
        for c in cs {
            self.ancestors(c, &mut all);
        }
        all.contains(concept)
    }
    fn property(&self, id: &str, path: &str) -> Option<Value> {
        self.instances.get(id)?.1.get(path).cloned()
    }
    fn instances_of(&self, concept: &str) -> Vec<String> {
        self.instances
            .keys()
            .filter(|i| self.isa(i, concept))
            .cloned()
            .collect()
    }
    fn label(&self, id: &str, _lang: &str) -> Option<String> {
        self.property(id, "label")
            .and_then(|v| v.as_str().map(str::to_string))
    }
    fn fits(&self, a: &str, b: &str) -> Option<bool> {
        let d = |x: &str, p: &str| self.property(x, p).and_then(|v| v.as_f64());
        if self.isa(a, "WatchScrew") {
            return Some(
                d(a, "screw_diameter_mm")? == d(b, "screw_diameter_mm")?
                    && d(a, "screw_length_mm")? <= d(b, "hole_depth_mm")?,
            );
        }
        Some(d(a, "glass_diameter_mm")? == d(b, "glass_diameter_mm")?)
    }
}

pub fn mrk40_kb() -> FakeKb {
    let mut kb = FakeKb::default();
    for c in [
        "LocationEntity",
        "ObjectEntity",
        "Location",
        "Robot",
        "GraspableEntity",
        "StorableEntity",
        "GlueableEntity",
        "ScrewableEntity",
        "PaintableEntity",
        "InspectableEntity",
        "Interface",
    ] {
        kb = kb.concept(c, &[]);
    }
    kb.concept("GoldFinish", &["InspectableEntity"])
        .concept("WatchComponent", &["ObjectEntity", "GraspableEntity", "StorableEntity", "InspectableEntity"])
        .concept("Housing", &["WatchComponent"])
        .concept("Clockwork", &["WatchComponent"])
        .concept("CoverGlass", &["WatchComponent", "GlueableEntity"])
        .concept("Band", &["WatchComponent"])
        .concept("WatchScrew", &["WatchComponent", "ScrewableEntity"])
        .concept("Screw", &["WatchComponent"])
        .concept("FinishedWristwatch", &["ObjectEntity", "GraspableEntity", "StorableEntity", "InspectableEntity"])
        .instance("storage", &["Location"], json!({}))
        .instance("yumi_cell", &["Location"], json!({}))
        .instance("kuka_cell", &["Location"], json!({}))
        .instance("workbench", &["Location"], json!({}))
        .instance("shipping", &["Location"], json!({}))
        .instance("edelgold_b_minus", &["Housing", "GoldFinish", "GlueableEntity"], json!({"location": "storage", "label": "EdelGold B-", "glass_diameter_mm": 45, "screw_diameter_mm": 1.0, "hole_depth_mm": 3.5}))
        .instance("berger_classic", &["Housing"], json!({"location": "workbench", "label": "Berger Classic"}))
        .instance("crystalclear_45mm", &["CoverGlass"], json!({"location": "storage", "label": "Crystalclear 45mm", "glass_diameter_mm": 45}))
        .instance("crystalclear_40mm", &["CoverGlass"], json!({"location": "storage", "glass_diameter_mm": 40}))
        .instance("screws_m1_5mm", &["WatchScrew"], json!({"location": "storage", "screw_diameter_mm": 1.0, "screw_length_mm": 5.0}))
        .instance("screws_m1_3mm", &["WatchScrew"], json!({"location": "storage", "screw_diameter_mm": 1.0, "screw_length_mm": 3.0}))
        .instance("watch_1", &["FinishedWristwatch", "GoldFinish"], json!({"location": "workbench", "label": "finished watch"}))
        .instance("watch_2", &["FinishedWristwatch"], json!({"location": "workbench"}))
}

pub fn study_kb() -> FakeKb {
    // mirrors kb/study: pieces in the warehouse, black; a workpiece with a start piece
    let mut kb = FakeKb::default();
    for c in [
        "LocationEntity",
        "ObjectEntity",
        "Location",
        "Robot",
        "GraspableEntity",
        "StorableEntity",
        "GlueableEntity",
        "ScrewableEntity",
        "PaintableEntity",
        "Colour",
        "Direction",
    ] {
        kb = kb.concept(c, &[]);
    }
    kb.concept(
        "StudyPiece",
        &[
            "ObjectEntity",
            "GraspableEntity",
            "StorableEntity",
            "PaintableEntity",
            "GlueableEntity",
            "ScrewableEntity",
        ],
    )
    .concept("Ball", &["StudyPiece"])
    .concept("Cube", &["StudyPiece"])
    .concept("StartPiece", &["StudyPiece"])
    .concept(
        "Workpiece",
        &["ObjectEntity", "GraspableEntity", "StorableEntity"],
    )
    .instance("warehouse", &["Location"], json!({}))
    .instance("paint_station", &["Location"], json!({}))
    .instance("workbench", &["Location"], json!({}))
    .instance("shipping", &["Location"], json!({}))
    .instance(
        "workpiece_1",
        &["Workpiece"],
        json!({"location": "workbench", "last_added": "start_piece"}),
    )
    .instance(
        "start_piece",
        &["StartPiece"],
        json!({"location": "workpiece_1", "attached_to": "workpiece_1", "grid_x": 0, "grid_y": 0}),
    )
    .instance(
        "ball_1",
        &["Ball"],
        json!({"location": "warehouse", "colour": "black"}),
    )
    .instance(
        "cube_1",
        &["Cube"],
        json!({"location": "warehouse", "colour": "black"}),
    )
}
