mod common;
#[test]
fn dbg() {
    let kb = common::load("mrk40");
    println!("{:#?}", kb.fit_report("precise_clock_a3", "edelgold_b_minus"));
}
