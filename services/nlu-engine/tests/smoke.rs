use skillmesh_nlu_engine::*;
#[test]
fn smoke() {
    for f in ["mrk40", "study"] {
        let spec = CorpusSpec::from_yaml(&std::fs::read_to_string(format!("tests/fixtures/{f}.yaml")).unwrap()).unwrap();
        let t = std::time::Instant::now();
        let m = Model::train(&spec).unwrap();
        eprintln!("{f}: trained in {:?} {:?}", t.elapsed(), m.stats);
        for s in ["Please bring me the EdelGold B-", "Glue a Crystalclear 45mm cover glass to my current workpiece.", "Hand me the appropriate screws", "Send the finished watch to the customer.", "Male den Würfel rot an", "klebe die Kugel links an", "what time is it", "ja", "bring mir den roten würfel"] {
            let t = std::time::Instant::now();
            let p = m.parse(s, None);
            eprintln!("{:?} {s} -> {} {:.2} {} {:?}", t.elapsed(), p.intent, p.confidence, p.language, p.entities.iter().map(|e| (e.slot.clone(), e.value.clone())).collect::<Vec<_>>());
        }
    }
}
