//! The default search: depth-first branch and bound (see the module documentation of
//! `search`).

use super::memo::{candidate, price_total, Memo, Oracle};
use super::{Candidate, Matcher, SearchOptions, SearchOutcome};
use crate::index::{prepare, Prepared};
use crate::requirement::TaskRequirement;
use crate::term::{Binding, LocationTerm};
use foldhash::HashMap;
use std::rc::Rc;

/// One way to serve a requirement: a robot and values for the requirement's variables.
#[derive(Clone, Debug)]
struct Opt {
    /// static value × estimate: the part of the cost this choice adds for sure.
    cost: f64,
    /// `cost` + the robot's fixed charge (value × queued work) split over every robot
    /// requirement it could serve: the admissible per-requirement share of that charge.
    share: f64,
    est: f64,
    robot: u32,
    values: Rc<[u32]>,
}

/// The values of a requirement's variables (`None`: open), packed into one number when
/// they fit (mixed radix, 0 for open), so memo lookups do not allocate.
#[derive(Clone, Debug, PartialEq, Eq, Hash)]
enum BindKey {
    Packed(u128),
    Long(Vec<Option<u32>>),
}

impl BindKey {
    fn of(values: impl Iterator<Item = Option<u32>> + Clone, locations: usize) -> BindKey {
        let radix = locations as u128 + 1;
        let mut packed: u128 = 1;
        for v in values.clone() {
            let digit = v.map_or(0, |l| l as u128 + 1);
            match packed.checked_mul(radix).and_then(|p| p.checked_add(digit)) {
                Some(p) => packed = p,
                None => return BindKey::Long(values.collect()),
            }
        }
        BindKey::Packed(packed)
    }
}

/// Options sorted by `share`.
struct OptList {
    opts: Vec<Opt>,
    min_cost: f64,
    min_share: f64,
}

/// Two admissible bounds are kept side by side; a branch is cut when either reaches the
/// best cost. `g` is the exact cost so far with static values (estimates plus the fixed
/// charge of every robot used); the bound adds each open requirement's cheapest `cost`.
/// `g_share` counts every robot's fixed charge as `share`s instead: a robot that serves
/// m <= k requirements pays m/k of its charge there, never more than the real charge, so
/// `g_share` + each open requirement's cheapest `share` is a lower bound too, and unlike
/// the first it sees the queued work of robots not chosen yet.
struct Dfs<'m, 't> {
    p: &'m Prepared,
    o: Oracle<'m, 't>,
    bind: Vec<Option<u32>>,
    assign: Vec<Option<(u32, f64)>>,
    uses: HashMap<u32, u32>,
    g: f64,
    g_share: f64,
    best: f64,
    best_leaf: Option<BestLeaf>,
    /// Scratch of `leaf` (no allocation per leaf).
    leaf_robots: Vec<u32>,
    leaf_est: Vec<f64>,
    leaf_values: Vec<u32>,
    /// Scratch buffers of `run`, one per level in use.
    pool: Vec<NodeScratch>,
    lists: HashMap<(usize, BindKey), Rc<OptList>>,
    counts: HashMap<(usize, BindKey), usize>,
    /// Per fleet robot: fixed charge / number of requirements it could serve.
    share: Vec<f64>,
    /// Per requirement, before its variables are bound: the estimator's lower bounds.
    cheap_cost: Vec<f64>,
    cheap_share: Vec<f64>,
    branch_on_variable_above: usize,
    eager_checks: bool,
}

impl Dfs<'_, '_> {
    /// Requirement `j`'s variables as they are bound now.
    fn values(&self, j: usize) -> impl Iterator<Item = Option<u32>> + Clone + '_ {
        self.p.rrs[j].vars.iter().map(|&v| self.bind[v])
    }

    fn key(&self, j: usize) -> BindKey {
        BindKey::of(self.values(j), self.o.m.fleet.locs.len())
    }

    fn fully_bound(&self, j: usize) -> bool {
        self.p.rrs[j].vars.iter().all(|&v| self.bind[v].is_some())
    }

    /// How many (robot, values) options requirement `j` has under `key` (its variables'
    /// values now).
    fn count(&mut self, j: usize, key: &BindKey) -> usize {
        let map_key = (j, key.clone());
        if let Some(&c) = self.counts.get(&map_key) {
            return c;
        }
        let key: Vec<Option<u32>> = self.values(j).collect();
        let c = self.p.rrs[j]
            .feasible
            .iter()
            .map(|f| {
                let mut n = 1usize;
                for (k, b) in key.iter().enumerate() {
                    match b {
                        Some(l) if !f.allowed[k].contains(*l) => return 0,
                        Some(_) => {}
                        None => n = n.saturating_mul(f.allowed[k].count()),
                    }
                }
                n
            })
            .fold(0usize, |a, b| a.saturating_add(b));
        self.counts.insert(map_key, c);
        c
    }

    /// The estimate of an option, if it has a usable one (and, with eager checks, passes
    /// its check).
    fn option_estimate(&mut self, robot: u32, j: usize, values: &[u32]) -> Option<f64> {
        let est = self.o.estimate(robot, j as u32, values).ok()?;
        (!self.eager_checks || self.o.check_passes(robot, j as u32, values)).then_some(est)
    }

    /// Requirement `j`'s options in this node: the node's copy (`lists`, by requirement),
    /// else the memoised list under its key, kept in the node from then on.
    fn node_list(
        &mut self,
        lists: &mut [Option<Rc<OptList>>],
        keys: &[BindKey],
        j: usize,
    ) -> Rc<OptList> {
        lists[j]
            .get_or_insert_with(|| self.list(j, &keys[j]))
            .clone()
    }

    /// Requirement `j`'s options under `key`, cheapest share first (memoised).
    fn list(&mut self, j: usize, key: &BindKey) -> Rc<OptList> {
        let map_key = (j, key.clone());
        if let Some(l) = self.lists.get(&map_key) {
            return l.clone();
        }
        let key: Vec<Option<u32>> = self.values(j).collect();
        let mut opts = Vec::new();
        let p = self.p;
        if key.iter().all(Option::is_some) {
            // Fast path, the common case: every variable bound, one value tuple for all.
            let values: Rc<[u32]> = key.iter().map(|b| b.expect("bound")).collect();
            for f in &p.rrs[j].feasible {
                if values
                    .iter()
                    .enumerate()
                    .any(|(k, &l)| !f.allowed[k].contains(l))
                {
                    continue;
                }
                if let Some(est) = self.option_estimate(f.robot, j, &values) {
                    let cost = self.o.m.fleet.values[f.robot as usize].static_total() * est;
                    let share = cost + self.share[f.robot as usize];
                    opts.push(Opt {
                        cost,
                        share,
                        est,
                        robot: f.robot,
                        values: values.clone(),
                    });
                }
            }
        }
        for f in p.rrs[j]
            .feasible
            .iter()
            .filter(|_| key.iter().any(Option::is_none))
        {
            if key
                .iter()
                .enumerate()
                .any(|(k, b)| b.is_some_and(|l| !f.allowed[k].contains(l)))
            {
                continue;
            }
            let choices: Vec<Vec<u32>> = key
                .iter()
                .enumerate()
                .map(|(k, b)| match b {
                    Some(l) => vec![*l],
                    None => f.allowed[k].iter().collect(),
                })
                .collect();
            let value = self.o.m.fleet.values[f.robot as usize].static_total();
            let mut values = vec![0u32; choices.len()];
            let mut idx = vec![0usize; choices.len()];
            loop {
                for (k, c) in choices.iter().enumerate() {
                    values[k] = c[idx[k]];
                }
                if let Some(est) = self.option_estimate(f.robot, j, &values) {
                    let cost = value * est;
                    opts.push(Opt {
                        cost,
                        share: cost + self.share[f.robot as usize],
                        est,
                        robot: f.robot,
                        values: Rc::from(values.as_slice()),
                    });
                }
                // odometer
                let mut k = 0;
                loop {
                    if k == choices.len() {
                        break;
                    }
                    idx[k] += 1;
                    if idx[k] < choices[k].len() {
                        break;
                    }
                    idx[k] = 0;
                    k += 1;
                }
                if k == choices.len() {
                    break;
                }
            }
        }
        opts.sort_by(|a, b| {
            a.share
                .total_cmp(&b.share)
                .then(a.robot.cmp(&b.robot))
                .then(a.values.cmp(&b.values))
        });
        let min_cost = opts.iter().map(|o| o.cost).fold(f64::INFINITY, f64::min);
        let min_share = opts.first().map_or(f64::INFINITY, |o| o.share);
        let l = Rc::new(OptList {
            opts,
            min_cost,
            min_share,
        });
        self.lists.insert(map_key, l.clone());
        l
    }

    fn run(&mut self) {
        let mut scratch = self.pool.pop().unwrap_or_default();
        self.node(&mut scratch);
        self.pool.push(scratch);
    }

    /// One search node; `s` is this level's scratch (the recursion takes its own).
    fn node(&mut self, s: &mut NodeScratch) {
        self.o.stats.nodes += 1;
        s.open.clear();
        s.open
            .extend((0..self.assign.len()).filter(|&j| self.assign[j].is_none()));
        let open = &s.open;
        if open.is_empty() {
            self.leaf();
            return;
        }
        // Each open requirement's key and memoised list, looked up once per node.
        s.keys.clear();
        s.lists.clear();
        for j in 0..self.assign.len() {
            if self.assign[j].is_none() {
                let key = self.key(j);
                s.lists.push(self.lists.get(&(j, key.clone())).cloned());
                s.keys.push(key);
            } else {
                s.lists.push(None);
                s.keys.push(BindKey::Packed(0));
            }
        }
        // Bound first, cheapest information first (memoised lists, then concrete
        // requirements with few robots, then the estimator's bounds for requirements whose
        // variables are open), so that most nodes are cut before any new question is asked.
        let cut = |d: &Self, c: f64, s: f64| d.g + c >= d.best || d.g_share + s >= d.best;
        s.order.clear();
        s.order.extend(open.iter().map(|&j| {
            (
                s.lists[j].is_none(),
                !self.fully_bound(j),
                self.p.rrs[j].feasible.len(),
                j,
            )
        }));
        s.order.sort_unstable();
        let bounds = &mut s.bounds;
        bounds.clear();
        bounds.resize(self.assign.len(), (0.0, 0.0));
        let (mut lb_cost, mut lb_share) = (0.0, 0.0);
        for &(no_list, open_vars, _, j) in &s.order {
            let (c, sh) = if !no_list || !open_vars {
                let l = self.node_list(&mut s.lists, &s.keys, j);
                (l.min_cost, l.min_share)
            } else {
                (self.cheap_cost[j], self.cheap_share[j])
            };
            bounds[j] = (c, sh);
            lb_cost += c;
            lb_share += sh;
            if cut(self, lb_cost, lb_share) {
                self.o.stats.pruned += 1;
                return;
            }
        }
        // Bind variables first: until a variable is bound the requirements using it only
        // have the estimator's loose lower bound. Among those (or else among all), branch
        // on the requirement with the fewest options.
        let mut star = open[0];
        let mut star_rank = (true, usize::MAX);
        for &j in open {
            let bound = self.fully_bound(j);
            let c = if bound {
                self.node_list(&mut s.lists, &s.keys, j).opts.len()
            } else {
                self.count(j, &s.keys[j])
            };
            if c == 0 {
                self.o.stats.pruned += 1;
                return;
            }
            if (bound, c) < star_rank {
                star = j;
                star_rank = (bound, c);
            }
        }
        if !star_rank.0 && star_rank.1 > self.branch_on_variable_above {
            self.branch_on_variable(star);
            return;
        }
        let star_list = self.node_list(&mut s.lists, &s.keys, star);
        let (mut rest_cost, mut rest_share) = (0.0, 0.0);
        for &j in open.iter().filter(|&&j| j != star) {
            rest_cost += bounds[j].0;
            rest_share += bounds[j].1;
        }
        if cut(
            self,
            star_list.min_cost + rest_cost,
            star_list.min_share + rest_share,
        ) {
            self.o.stats.pruned += 1;
            return;
        }
        for opt in &star_list.opts {
            if self.g_share + opt.share + rest_share >= self.best {
                self.o.stats.pruned += 1;
                break;
            }
            let r = opt.robot as usize;
            let new_robot = self.uses.get(&opt.robot).copied().unwrap_or(0) == 0;
            let fixed = if new_robot {
                self.o.m.fleet.values[r].static_total() * self.o.m.fleet.robots[r].queued_work_s
            } else {
                0.0
            };
            if self.g + opt.cost + fixed + rest_cost >= self.best {
                self.o.stats.pruned += 1;
                continue;
            }
            if self.o.known_failed(opt.robot, star as u32, &opt.values) {
                continue;
            }
            let newly = &mut s.newly;
            newly.clear();
            for (k, &v) in self.p.rrs[star].vars.iter().enumerate() {
                if self.bind[v].is_none() {
                    self.bind[v] = Some(opt.values[k]);
                    newly.push(v);
                }
            }
            *self.uses.entry(opt.robot).or_insert(0) += 1;
            self.assign[star] = Some((opt.robot, opt.est));
            let (g, g_share) = (self.g, self.g_share);
            self.g += opt.cost + fixed;
            self.g_share += opt.share;
            self.run();
            self.g = g;
            self.g_share = g_share;
            self.assign[star] = None;
            *self.uses.get_mut(&opt.robot).expect("used") -= 1;
            for &v in newly.iter() {
                self.bind[v] = None;
            }
        }
    }

    /// Binds the open variable of requirement `j` with the fewest candidate locations to
    /// each of them in turn (every solution binds it to one of them).
    fn branch_on_variable(&mut self, j: usize) {
        let p = self.p;
        let prr = &p.rrs[j];
        let mut best: Option<(usize, Vec<u32>)> = None;
        for (k, &v) in prr.vars.iter().enumerate() {
            if self.bind[v].is_some() {
                continue;
            }
            let mut values: Vec<u32> = prr
                .feasible
                .iter()
                .flat_map(|f| f.allowed[k].iter())
                .collect();
            values.sort_unstable();
            values.dedup();
            if best.as_ref().is_none_or(|(_, b)| values.len() < b.len()) {
                best = Some((v, values));
            }
        }
        let Some((v, values)) = best else { return };
        for l in values {
            self.bind[v] = Some(l);
            self.run();
        }
        self.bind[v] = None;
    }

    /// A complete assignment: kept (as indices; the candidate is built once, at the end)
    /// when it is cheaper than the best so far and passes its checks.
    fn leaf(&mut self) {
        self.o.stats.combinations += 1;
        self.o.stats.satisfying += 1;
        let (robots, est) = (&mut self.leaf_robots, &mut self.leaf_est);
        robots.clear();
        est.clear();
        for a in &self.assign {
            let (r, e) = a.expect("complete");
            robots.push(r);
            est.push(e);
        }
        let (p, locs) = (self.p, &self.o.m.fleet.locs);
        let bind = &self.bind;
        let total = price_total(self.o.m.fleet, self.o.tr, robots, est, |t| match t {
            LocationTerm::Location(l) => Some(l.as_str()),
            LocationTerm::Variable(v) => p
                .vars
                .binary_search(v)
                .ok()
                .and_then(|i| bind[i])
                .map(|l| locs[l as usize].as_str()),
        });
        if total >= self.best {
            return;
        }
        let values = &mut self.leaf_values;
        for (j, &r) in self.leaf_robots.iter().enumerate() {
            values.clear();
            values.extend(self.p.rrs[j].vars.iter().map(|&v| bind[v].expect("bound")));
            if !self.o.check_passes(r, j as u32, values) {
                return;
            }
        }
        self.best = total;
        self.best_leaf = Some(BestLeaf {
            robots: self.leaf_robots.clone(),
            est: self.leaf_est.clone(),
            bind: bind.iter().map(|l| l.expect("bound")).collect(),
        });
    }

    /// The best leaf as a candidate: binding by name and the priced breakdown (whose total
    /// is the leaf's, bit for bit: both go through the same `robot_share`).
    fn best_candidate(&self) -> Option<Candidate> {
        let b = self.best_leaf.as_ref()?;
        let locs = &self.o.m.fleet.locs;
        let binding: Binding = self
            .p
            .vars
            .iter()
            .zip(&b.bind)
            .map(|(v, &l)| (v.clone(), locs[l as usize].clone()))
            .collect();
        let cost = self.o.price(&b.robots, &b.est, &binding);
        Some(candidate(self.o.m.fleet, &b.robots, binding, cost))
    }
}

/// The buffers of one search node, reused from node to node.
#[derive(Default)]
struct NodeScratch {
    open: Vec<usize>,
    order: Vec<(bool, bool, usize, usize)>,
    bounds: Vec<(f64, f64)>,
    newly: Vec<usize>,
    /// Per requirement: its key and its memoised option list, if any (open ones only).
    keys: Vec<BindKey>,
    lists: Vec<Option<Rc<OptList>>>,
}

/// The cheapest complete assignment found so far, as indices.
struct BestLeaf {
    robots: Vec<u32>,
    est: Vec<f64>,
    bind: Vec<u32>,
}

/// The default search: branch and bound, same optimum as [`exhaustive`](super::exhaustive).
pub fn search(m: &Matcher<'_>, tr: &TaskRequirement, opts: &SearchOptions) -> SearchOutcome {
    search_memo(m, tr, opts, Memo::default()).0
}

pub(super) fn search_memo<'t>(
    m: &Matcher<'_>,
    tr: &'t TaskRequirement,
    opts: &SearchOptions,
    memo: Memo<'t>,
) -> (SearchOutcome, Memo<'t>) {
    let mut p = prepare(m.fleet, tr, m.domains);
    let removed = std::mem::take(&mut p.removed);
    let rr_vars = p.rrs.iter().map(|r| r.vars.clone()).collect();
    let o = Oracle::new(m, tr, &p.vars, rr_vars, opts.max_rejections, memo);
    let rrs = &p.rrs;
    if !p.unsatisfiable.is_empty() {
        let out = SearchOutcome {
            best: None,
            stats: o.stats,
            rejected: vec![],
            unsatisfiable: p.unsatisfiable.clone(),
            removed,
            stopped_at_cap: false,
        };
        return (out, o.memo);
    }
    // How many requirements each robot could serve: its fixed charge is split over them.
    let fleet = m.fleet;
    let mut serves = vec![0u32; fleet.robots.len()];
    for prr in rrs {
        for f in &prr.feasible {
            serves[f.robot as usize] += 1;
        }
    }
    let share: Vec<f64> = (0..fleet.robots.len())
        .map(|r| match serves[r] {
            0 => 0.0,
            k => fleet.values[r].static_total() * fleet.robots[r].queued_work_s / k as f64,
        })
        .collect();
    let (mut cheap_cost, mut cheap_share) = (Vec::new(), Vec::new());
    for (j, prr) in rrs.iter().enumerate() {
        let (mut c, mut s) = (f64::INFINITY, f64::INFINITY);
        for f in &prr.feasible {
            let r = f.robot as usize;
            let lb = m
                .estimator
                .lower_bound(&fleet.robots[r], j, &tr.requirements()[j]);
            let lb = if lb.is_finite() && lb > 0.0 { lb } else { 0.0 };
            let cost = fleet.values[r].static_total() * lb;
            c = c.min(cost);
            s = s.min(cost + share[r]);
        }
        cheap_cost.push(c);
        cheap_share.push(s);
    }
    let mut dfs = Dfs {
        p: &p,
        o,
        bind: vec![None; p.vars.len()],
        assign: vec![None; rrs.len()],
        uses: HashMap::default(),
        g: 0.0,
        g_share: 0.0,
        best: opts.upper_bound,
        best_leaf: None,
        leaf_robots: Vec::new(),
        leaf_est: Vec::new(),
        leaf_values: Vec::new(),
        pool: Vec::new(),
        lists: HashMap::default(),
        counts: HashMap::default(),
        share,
        cheap_cost,
        cheap_share,
        branch_on_variable_above: opts.branch_on_variable_above,
        eager_checks: opts.eager_checks,
    };
    dfs.run();
    let out = SearchOutcome {
        best: dfs.best_candidate(),
        stats: dfs.o.stats,
        rejected: dfs.o.rejected,
        unsatisfiable: vec![],
        removed,
        stopped_at_cap: false,
    };
    (out, dfs.o.memo)
}
