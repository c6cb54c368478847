use skillmesh_skills::bench::*;
use skillmesh_skills::*;
fn main() {
    let (nr, nl) = (1000usize, 100usize);
    let seed = 42u64 ^ ((nr as u64) << 20) ^ nl as u64;
    let (robots, locs) = synthetic_factory(nr, nl, seed);
    let alts = synthetic_alternatives(&locs, 2, 5, seed);
    let est = SyntheticEstimator::new(&robots, &locs, seed);
    let fleet = Fleet::new(&robots, &CostModel::default()).unwrap();
    let d = Domains::new();
    let m = Matcher {
        fleet: &fleet,
        estimator: &est,
        check: &accept_all,
        domains: &d,
    };
    let out = search_alternatives(&m, &alts, &SearchOptions::default());
    for a in &out.per_alternative {
        println!(
            "{} nodes {} leaves {} est {} best {:?}",
            a.label, a.stats.nodes, a.stats.combinations, a.stats.estimates, a.best_cost
        );
    }
    println!("{:?}", alts[0].requirement);
    let b = out.best.unwrap();
    println!(
        "{} {:?} {:?}",
        out.best_label.unwrap(),
        b.assignment,
        b.binding
    );
    for r in &b.cost.robots {
        println!("{:?}", r);
    }
}
