//! Finding the cheapest robot assignment for a task requirement (§6.3): which robot serves
//! each robot requirement, which locations the variables take, checked with the adapters,
//! priced by the cost metric.
//!
//! [`exhaustive`] is the reference: it enumerates every binding × every assignment over the
//! relevant robots, exactly as the thesis describes, and tests each with Definitions 4/6/9.
//! [`search`] finds the same optimum by depth-first branch and bound:
//! - it only considers robots that can serve a requirement (capability index, location
//!   bitsets) and binds a variable only to locations where robots can use every capability
//!   it appears under (arc consistency across all requirements sharing the variable);
//! - it branches first on requirements with open variables (until bound, their cost is only
//!   known through the estimator's lower bound), among them on the one with fewest options,
//!   and tries options cheapest first;
//! - it cuts a branch when either of two admissible lower bounds reaches the best cost found
//!   (see `Dfs`): exact cost so far + each open requirement's cheapest estimate, or the same
//!   with every robot's fixed charge (value × queued work) spread over the requirements it
//!   could serve. Robot values without the location part are used in both (it is >= 0).
//!
//! Checks are asked lazily, for candidates that would become the new best; a rejected
//! (robot, requirement, binding) is remembered and skipped from then on. Both searches price
//! a candidate with the same function, so equal candidates cost exactly equal.

use crate::cost::{CostBreakdown, RobotCost};
use crate::index::{describe, prepare, relevant_robots, Fleet, Prepared, RemovedRobot};
use crate::oracle::{ActionCheck, Query, RuntimeEstimator};
use crate::requirement::{RobotCollection, RobotRequirement, TaskRequirement};
use crate::satisfy::skillset_satisfies;
use crate::term::{Binding, Domains};
use serde::Serialize;
use std::collections::HashMap;
use std::rc::Rc;
use std::time::{Duration, Instant};

/// Everything the matcher needs besides the task requirement.
pub struct Matcher<'a> {
    pub fleet: &'a Fleet<'a>,
    pub estimator: &'a dyn RuntimeEstimator,
    pub check: &'a dyn ActionCheck,
    /// Per-variable location domains (variables without one range over all locations).
    pub domains: &'a Domains,
}

/// A solution: who serves which robot requirement, where the variables point, what it costs.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Candidate {
    /// Robot id per robot requirement (by index).
    pub assignment: Vec<String>,
    pub binding: Binding,
    /// The distinct robots (Definition 8).
    pub collection: RobotCollection,
    pub cost: CostBreakdown,
}

/// A robot excluded for one robot requirement under one binding, and why.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Rejection {
    pub robot: String,
    pub requirement: usize,
    pub binding: Binding,
    pub reason: String,
}

#[derive(Clone, Debug, Default, PartialEq, Serialize)]
pub struct SearchStats {
    /// Complete (binding, assignment) combinations looked at.
    pub combinations: u64,
    /// Combinations that satisfy Definition 9 (exhaustive) / complete candidates priced (search).
    pub satisfying: u64,
    /// Search nodes expanded (search only).
    pub nodes: u64,
    /// Branches cut by the bound (search only).
    pub pruned: u64,
    pub estimates: u64,
    pub checks: u64,
    pub rejections: u64,
}

impl SearchStats {
    fn add(&mut self, o: &SearchStats) {
        self.combinations += o.combinations;
        self.satisfying += o.satisfying;
        self.nodes += o.nodes;
        self.pruned += o.pruned;
        self.estimates += o.estimates;
        self.checks += o.checks;
        self.rejections += o.rejections;
    }
}

#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct SearchOutcome {
    /// The cheapest candidate that passed every check, if any (and, with an initial bound,
    /// only if cheaper than it).
    pub best: Option<Candidate>,
    pub stats: SearchStats,
    /// Rejections by checks or unusable estimates, up to `max_rejections`.
    pub rejected: Vec<Rejection>,
    /// Requirements no robot can serve (the reason the task is infeasible).
    pub unsatisfiable: Vec<String>,
    pub removed: Vec<RemovedRobot>,
    /// True when the exhaustive search hit its combination or time cap: `best` is then only
    /// the best of what was enumerated.
    pub stopped_at_cap: bool,
}

#[derive(Clone, Debug)]
pub struct SearchOptions {
    /// Only candidates strictly cheaper than this are of interest (shared across
    /// alternatives).
    pub upper_bound: f64,
    pub max_rejections: usize,
}

impl Default for SearchOptions {
    fn default() -> Self {
        SearchOptions {
            upper_bound: f64::INFINITY,
            max_rejections: 100,
        }
    }
}

#[derive(Clone, Debug)]
pub struct ExhaustiveOptions {
    pub max_combinations: Option<u64>,
    pub time_limit: Option<Duration>,
    pub max_rejections: usize,
}

impl Default for ExhaustiveOptions {
    fn default() -> Self {
        ExhaustiveOptions {
            max_combinations: Some(10_000_000),
            time_limit: None,
            max_rejections: 100,
        }
    }
}

/// (robot, requirement content id, packed values of the requirement's variables).
type Key = (u32, u32, u64);

/// Memoised answers of the estimator and the checks, keyed by (robot, requirement content,
/// values of the requirement's variables). Shared by all alternatives of one call: the
/// alternatives of a task repeat the same segments, and every answer may be a bus round
/// trip. So a question is asked once per call for equal requirement content, with the
/// `index` of the first requirement that had it.
#[derive(Default)]
pub(crate) struct Memo {
    contents: HashMap<RobotRequirement, u32>,
    estimates: HashMap<Key, Result<f64, String>>,
    checks: HashMap<Key, Result<(), String>>,
    /// Value tuples too long to pack into a u64 get an id here.
    long_values: HashMap<Vec<u32>, u64>,
}

impl Memo {
    /// Packs location indices (all < `n`) into one number: mixed radix when it fits, an
    /// interned id (top bit set) otherwise. Injective either way.
    fn pack(&mut self, values: &[u32], n: usize) -> u64 {
        let radix = n as u64 + 1;
        let mut packed: u64 = 1;
        for &v in values {
            match packed
                .checked_mul(radix)
                .and_then(|p| p.checked_add(v as u64))
            {
                Some(p) if p < 1 << 63 => packed = p,
                _ => {
                    let next = self.long_values.len() as u64 | 1 << 63;
                    return *self.long_values.entry(values.to_vec()).or_insert(next);
                }
            }
        }
        packed
    }
}

struct Oracle<'m> {
    m: &'m Matcher<'m>,
    tr: &'m TaskRequirement,
    vars: &'m [String],
    rr_vars: Vec<Vec<usize>>,
    /// Content id per requirement index.
    content: Vec<u32>,
    memo: Memo,
    stats: SearchStats,
    rejected: Vec<Rejection>,
    max_rejections: usize,
}

impl<'m> Oracle<'m> {
    fn new(
        m: &'m Matcher<'m>,
        tr: &'m TaskRequirement,
        vars: &'m [String],
        max_rejections: usize,
        mut memo: Memo,
    ) -> Self {
        let content = tr
            .requirements()
            .iter()
            .map(|rr| {
                let next = memo.contents.len() as u32;
                *memo.contents.entry(rr.clone()).or_insert(next)
            })
            .collect();
        let rr_vars = tr
            .requirements()
            .iter()
            .map(|rr| {
                rr.variables()
                    .iter()
                    .map(|v| vars.binary_search_by(|x| x.as_str().cmp(v)).expect("var"))
                    .collect()
            })
            .collect();
        Oracle {
            m,
            tr,
            vars,
            rr_vars,
            content,
            memo,
            stats: SearchStats::default(),
            rejected: Vec::new(),
            max_rejections,
        }
    }

    fn with_query<T>(
        &self,
        robot: u32,
        rr: u32,
        values: &[u32],
        f: impl FnOnce(&Query<'_>) -> T,
    ) -> T {
        let locs = &self.m.fleet.locs;
        let bound: Vec<(&str, &str)> = self.rr_vars[rr as usize]
            .iter()
            .zip(values)
            .map(|(&v, &l)| (self.vars[v].as_str(), locs[l as usize].as_str()))
            .collect();
        let q = Query {
            robot: &self.m.fleet.robots[robot as usize],
            index: rr as usize,
            requirement: &self.tr.requirements()[rr as usize],
            bound: &bound,
        };
        f(&q)
    }

    fn reject(&mut self, robot: u32, rr: u32, values: &[u32], reason: String) {
        self.stats.rejections += 1;
        if self.rejected.len() < self.max_rejections {
            let binding = self.with_query(robot, rr, values, |q| q.binding());
            self.rejected.push(Rejection {
                robot: self.m.fleet.robots[robot as usize].id.clone(),
                requirement: rr as usize,
                binding,
                reason,
            });
        }
    }

    fn key(&mut self, robot: u32, rr: u32, values: &[u32]) -> Key {
        let packed = self.memo.pack(values, self.m.fleet.locs.len());
        (robot, self.content[rr as usize], packed)
    }

    fn estimate(&mut self, robot: u32, rr: u32, values: &[u32]) -> Result<f64, String> {
        let key = self.key(robot, rr, values);
        if let Some(r) = self.memo.estimates.get(&key) {
            return r.clone();
        }
        self.stats.estimates += 1;
        let s = self.with_query(robot, rr, values, |q| self.m.estimator.estimate(q));
        let r = if s.is_finite() && s >= 0.0 {
            Ok(s)
        } else {
            let reason = format!("runtime estimate {s} is not a finite number >= 0");
            self.reject(robot, rr, values, reason.clone());
            Err(reason)
        };
        self.memo.estimates.insert(key, r.clone());
        r
    }

    fn known_failed(&self, robot: u32, rr: u32, values: &[u32]) -> bool {
        let radix = self.m.fleet.locs.len() as u64 + 1;
        let mut packed: u64 = 1;
        for &v in values {
            match packed
                .checked_mul(radix)
                .and_then(|p| p.checked_add(v as u64))
            {
                Some(p) if p < 1 << 63 => packed = p,
                _ => {
                    return match self.memo.long_values.get(values) {
                        Some(&id) => matches!(
                            self.memo
                                .checks
                                .get(&(robot, self.content[rr as usize], id)),
                            Some(Err(_))
                        ),
                        None => false,
                    };
                }
            }
        }
        matches!(
            self.memo
                .checks
                .get(&(robot, self.content[rr as usize], packed)),
            Some(Err(_))
        )
    }

    fn check(&mut self, robot: u32, rr: u32, values: &[u32]) -> Result<(), String> {
        let key = self.key(robot, rr, values);
        if let Some(r) = self.memo.checks.get(&key) {
            return r.clone();
        }
        self.stats.checks += 1;
        let r = self.with_query(robot, rr, values, |q| self.m.check.check(q));
        if let Err(reason) = &r {
            self.reject(robot, rr, values, reason.clone());
        }
        self.memo.checks.insert(key, r.clone());
        r
    }

    /// Prices a complete candidate; `est[j]` is the estimate for requirement `j`.
    fn price(&self, assign: &[u32], est: &[f64], binding: &Binding) -> CostBreakdown {
        price(self.m.fleet, self.tr, assign, est, binding)
    }
}

/// The exact cost of a candidate (shared by both searches so equal candidates cost equal).
pub(crate) fn price(
    fleet: &Fleet<'_>,
    tr: &TaskRequirement,
    assign: &[u32],
    est: &[f64],
    binding: &Binding,
) -> CostBreakdown {
    let mut order: Vec<u32> = Vec::new();
    for &r in assign {
        if !order.contains(&r) {
            order.push(r);
        }
    }
    let mut robots = Vec::with_capacity(order.len());
    let mut total = 0.0;
    for r in order {
        let robot = &fleet.robots[r as usize];
        let requirements: Vec<usize> = (0..assign.len()).filter(|&j| assign[j] == r).collect();
        let estimated_s: f64 = requirements.iter().map(|&j| est[j]).sum();
        let at_a_used_location = requirements.iter().any(|&j| {
            tr.requirements()[j]
                .entries()
                .flat_map(|(_, ls)| ls.iter())
                .any(|t| t.resolve(binding) == Some(robot.location.as_str()))
        });
        let location = if at_a_used_location {
            0.0
        } else {
            fleet.location_weight
        };
        let value = fleet.values[r as usize].with_location(location);
        let runtime_s = estimated_s + robot.queued_work_s;
        let cost = runtime_s * value.total;
        total += cost;
        robots.push(RobotCost {
            robot: robot.id.clone(),
            requirements,
            value,
            estimated_s,
            queued_s: robot.queued_work_s,
            runtime_s,
            cost,
        });
    }
    CostBreakdown { robots, total }
}

fn candidate(
    fleet: &Fleet<'_>,
    assign: &[u32],
    binding: Binding,
    cost: CostBreakdown,
) -> Candidate {
    let assignment: Vec<String> = assign
        .iter()
        .map(|&r| fleet.robots[r as usize].id.clone())
        .collect();
    let collection = assignment.iter().cloned().collect();
    Candidate {
        assignment,
        binding,
        collection,
        cost,
    }
}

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
struct Dfs<'m> {
    p: &'m Prepared,
    o: Oracle<'m>,
    bind: Vec<Option<u32>>,
    assign: Vec<Option<(u32, f64)>>,
    uses: HashMap<u32, u32>,
    g: f64,
    g_share: f64,
    best: f64,
    best_candidate: Option<Candidate>,
    lists: HashMap<(usize, Vec<Option<u32>>), Rc<OptList>>,
    counts: HashMap<(usize, Vec<Option<u32>>), usize>,
    /// Per fleet robot: fixed charge / number of requirements it could serve.
    share: Vec<f64>,
    /// Per requirement, before its variables are bound: the estimator's lower bounds.
    cheap_cost: Vec<f64>,
    cheap_share: Vec<f64>,
}

impl<'m> Dfs<'m> {
    fn key(&self, j: usize) -> Vec<Option<u32>> {
        self.p.rrs[j].vars.iter().map(|&v| self.bind[v]).collect()
    }

    fn has_list(&self, j: usize) -> bool {
        self.lists.contains_key(&(j, self.key(j)))
    }

    fn fully_bound(&self, j: usize) -> bool {
        self.p.rrs[j].vars.iter().all(|&v| self.bind[v].is_some())
    }

    fn count(&mut self, j: usize) -> usize {
        let key = self.key(j);
        if let Some(&c) = self.counts.get(&(j, key.clone())) {
            return c;
        }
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
        self.counts.insert((j, key), c);
        c
    }

    fn list(&mut self, j: usize) -> Rc<OptList> {
        let key = self.key(j);
        if let Some(l) = self.lists.get(&(j, key.clone())) {
            return l.clone();
        }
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
                if let Ok(est) = self.o.estimate(f.robot, j as u32, &values) {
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
                if let Ok(est) = self.o.estimate(f.robot, j as u32, &values) {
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
        self.lists.insert((j, key), l.clone());
        l
    }

    fn run(&mut self) {
        self.o.stats.nodes += 1;
        let open: Vec<usize> = (0..self.assign.len())
            .filter(|&j| self.assign[j].is_none())
            .collect();
        if open.is_empty() {
            self.leaf();
            return;
        }
        // Bound first, cheapest information first (memoised lists, then concrete
        // requirements with few robots, then the estimator's bounds for requirements whose
        // variables are open), so that most nodes are cut before any new question is asked.
        let cut = |d: &Self, c: f64, s: f64| d.g + c >= d.best || d.g_share + s >= d.best;
        let mut order: Vec<(bool, bool, usize, usize)> = open
            .iter()
            .map(|&j| {
                (
                    !self.has_list(j),
                    !self.fully_bound(j),
                    self.p.rrs[j].feasible.len(),
                    j,
                )
            })
            .collect();
        order.sort_unstable();
        let mut bounds = vec![(0.0, 0.0); self.assign.len()];
        let (mut lb_cost, mut lb_share) = (0.0, 0.0);
        for &(no_list, open_vars, _, j) in &order {
            let (c, s) = if !no_list || !open_vars {
                let l = self.list(j);
                (l.min_cost, l.min_share)
            } else {
                (self.cheap_cost[j], self.cheap_share[j])
            };
            bounds[j] = (c, s);
            lb_cost += c;
            lb_share += s;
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
        for &j in &open {
            let bound = self.fully_bound(j);
            let c = if bound {
                self.list(j).opts.len()
            } else {
                self.count(j)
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
        let star_list = self.list(star);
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
            let mut newly: Vec<usize> = Vec::new();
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
            for v in newly {
                self.bind[v] = None;
            }
        }
    }

    fn leaf(&mut self) {
        self.o.stats.combinations += 1;
        self.o.stats.satisfying += 1;
        let assign: Vec<u32> = self.assign.iter().map(|a| a.expect("complete").0).collect();
        let est: Vec<f64> = self.assign.iter().map(|a| a.expect("complete").1).collect();
        let binding: Binding = self
            .p
            .vars
            .iter()
            .zip(&self.bind)
            .map(|(v, l)| {
                (
                    v.clone(),
                    self.o.m.fleet.locs[l.expect("bound") as usize].clone(),
                )
            })
            .collect();
        let cost = self.o.price(&assign, &est, &binding);
        if cost.total >= self.best {
            return;
        }
        for (j, &r) in assign.iter().enumerate() {
            let values: Vec<u32> = self.p.rrs[j]
                .vars
                .iter()
                .map(|&v| self.bind[v].expect("bound"))
                .collect();
            if self.o.check(r, j as u32, &values).is_err() {
                return;
            }
        }
        self.best = cost.total;
        self.best_candidate = Some(candidate(self.o.m.fleet, &assign, binding, cost));
    }
}

/// The default search: branch and bound, same optimum as [`exhaustive`].
pub fn search(m: &Matcher<'_>, tr: &TaskRequirement, opts: &SearchOptions) -> SearchOutcome {
    search_memo(m, tr, opts, Memo::default()).0
}

fn search_memo(
    m: &Matcher<'_>,
    tr: &TaskRequirement,
    opts: &SearchOptions,
    memo: Memo,
) -> (SearchOutcome, Memo) {
    let p = prepare(m.fleet, tr, m.domains);
    let o = Oracle::new(m, tr, &p.vars, opts.max_rejections, memo);
    let rrs = &p.rrs;
    if !p.unsatisfiable.is_empty() {
        let out = SearchOutcome {
            best: None,
            stats: o.stats,
            rejected: vec![],
            unsatisfiable: p.unsatisfiable.clone(),
            removed: p.removed.clone(),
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
        uses: HashMap::new(),
        g: 0.0,
        g_share: 0.0,
        best: opts.upper_bound,
        best_candidate: None,
        lists: HashMap::new(),
        counts: HashMap::new(),
        share,
        cheap_cost,
        cheap_share,
    };
    dfs.run();
    let out = SearchOutcome {
        best: dfs.best_candidate,
        stats: dfs.o.stats,
        rejected: dfs.o.rejected,
        unsatisfiable: vec![],
        removed: p.removed.clone(),
        stopped_at_cap: false,
    };
    (out, dfs.o.memo)
}

/// The reference: every binding of every variable (its domain, or every location) × every
/// assignment of a relevant robot to every robot requirement, each tested with Definition 6
/// per requirement (= Definition 9 for the collection), estimated, checked and priced.
pub fn exhaustive(
    m: &Matcher<'_>,
    tr: &TaskRequirement,
    opts: &ExhaustiveOptions,
) -> SearchOutcome {
    exhaustive_bounded(
        m,
        tr,
        opts,
        f64::INFINITY,
        opts.max_combinations,
        Memo::default(),
    )
    .0
}

fn exhaustive_bounded(
    m: &Matcher<'_>,
    tr: &TaskRequirement,
    opts: &ExhaustiveOptions,
    upper_bound: f64,
    max_combinations: Option<u64>,
    memo: Memo,
) -> (SearchOutcome, Memo) {
    let fleet = m.fleet;
    let start = Instant::now();
    let vars: Vec<String> = tr.variables().into_iter().map(String::from).collect();
    let (relevant, removed) = relevant_robots(fleet, tr);
    let mut o = Oracle::new(m, tr, &vars, opts.max_rejections, memo);
    let choices: Vec<Vec<u32>> = vars
        .iter()
        .map(|v| match m.domains.get(v) {
            Some(d) => d
                .iter()
                .filter_map(|l| fleet.loc_ix.get(l).copied())
                .collect(),
            None => (0..fleet.locs.len() as u32).collect(),
        })
        .collect();
    let n = tr.len();
    let mut best = upper_bound;
    let mut best_candidate = None;
    let mut stopped = false;
    let mut any_satisfying = vec![false; n];
    let empty_choice = vars.is_empty() || choices.iter().all(|c| !c.is_empty());
    let mut bidx = vec![0usize; vars.len()];
    'bindings: while empty_choice && (n == 0 || !relevant.is_empty()) {
        let bvals: Vec<u32> = (0..vars.len()).map(|k| choices[k][bidx[k]]).collect();
        let binding: Binding = vars
            .iter()
            .zip(&bvals)
            .map(|(v, &l)| (v.clone(), fleet.locs[l as usize].clone()))
            .collect();
        let mut aidx = vec![0usize; n];
        loop {
            o.stats.combinations += 1;
            if max_combinations.is_some_and(|cap| o.stats.combinations > cap)
                || (o.stats.combinations.is_multiple_of(4096)
                    && opts.time_limit.is_some_and(|t| start.elapsed() > t))
            {
                o.stats.combinations -= 1;
                stopped = true;
                break 'bindings;
            }
            let assign: Vec<u32> = aidx.iter().map(|&i| relevant[i]).collect();
            let ok = (0..n).all(|j| {
                let s = skillset_satisfies(
                    &fleet.robots[assign[j] as usize].skillset,
                    &tr.requirements()[j],
                    &binding,
                );
                any_satisfying[j] |= s;
                s
            });
            if ok {
                o.stats.satisfying += 1;
                let values: Vec<Vec<u32>> = (0..n)
                    .map(|j| o.rr_vars[j].iter().map(|&v| bvals[v]).collect())
                    .collect();
                let est: Result<Vec<f64>, String> = (0..n)
                    .map(|j| o.estimate(assign[j], j as u32, &values[j]))
                    .collect();
                if let Ok(est) = est {
                    let checks_pass =
                        (0..n).all(|j| o.check(assign[j], j as u32, &values[j]).is_ok());
                    if checks_pass {
                        let cost = o.price(&assign, &est, &binding);
                        if cost.total < best {
                            best = cost.total;
                            best_candidate = Some(candidate(fleet, &assign, binding.clone(), cost));
                        }
                    }
                }
            }
            // next assignment
            let mut k = 0;
            while k < n {
                aidx[k] += 1;
                if aidx[k] < relevant.len() {
                    break;
                }
                aidx[k] = 0;
                k += 1;
            }
            if k == n {
                break;
            }
        }
        let mut k = 0;
        while k < vars.len() {
            bidx[k] += 1;
            if bidx[k] < choices[k].len() {
                break;
            }
            bidx[k] = 0;
            k += 1;
        }
        if k == vars.len() {
            break;
        }
    }
    let unsatisfiable = if stopped || best_candidate.is_some() {
        vec![]
    } else {
        (0..n)
            .filter(|&j| !any_satisfying[j])
            .map(|j| {
                format!(
                    "robot requirement #{j} {}: no in-service robot offers it",
                    describe(&tr.requirements()[j])
                )
            })
            .collect()
    };
    let out = SearchOutcome {
        best: best_candidate,
        stats: o.stats,
        rejected: o.rejected,
        unsatisfiable,
        removed,
        stopped_at_cap: stopped,
    };
    (out, o.memo)
}

/// A task requirement for one combination of skill-selector choices.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Alternative {
    pub label: String,
    pub requirement: TaskRequirement,
}

#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct AlternativeSummary {
    pub label: String,
    /// The best cost found in this alternative that beat the bound at the time (None when
    /// nothing did or it is infeasible).
    pub best_cost: Option<f64>,
    pub stats: SearchStats,
    pub unsatisfiable: Vec<String>,
    pub rejected: Vec<Rejection>,
    pub stopped_at_cap: bool,
}

#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct AlternativesOutcome {
    pub best_label: Option<String>,
    pub best: Option<Candidate>,
    pub per_alternative: Vec<AlternativeSummary>,
    pub stats: SearchStats,
    pub stopped_at_cap: bool,
}

fn summarize(label: &str, out: &SearchOutcome) -> AlternativeSummary {
    AlternativeSummary {
        label: label.to_string(),
        best_cost: out.best.as_ref().map(|c| c.cost.total),
        stats: out.stats.clone(),
        unsatisfiable: out.unsatisfiable.clone(),
        rejected: out.rejected.clone(),
        stopped_at_cap: out.stopped_at_cap,
    }
}

/// The cheapest candidate over all alternatives; each alternative is searched only for
/// candidates cheaper than the best so far (the bound is shared). Ties keep the earlier.
/// Estimates and checks are asked once per (robot, requirement content, binding) for the
/// whole call, so the estimator and the check must answer by content (not by `index`).
pub fn search_alternatives(
    m: &Matcher<'_>,
    alternatives: &[Alternative],
    opts: &SearchOptions,
) -> AlternativesOutcome {
    let mut bound = opts.upper_bound;
    let mut out = AlternativesOutcome {
        best_label: None,
        best: None,
        per_alternative: vec![],
        stats: SearchStats::default(),
        stopped_at_cap: false,
    };
    let mut memo = Memo::default();
    for alt in alternatives {
        let o = SearchOptions {
            upper_bound: bound,
            ..opts.clone()
        };
        let (r, back) = search_memo(m, &alt.requirement, &o, memo);
        memo = back;
        out.stats.add(&r.stats);
        out.per_alternative.push(summarize(&alt.label, &r));
        if let Some(c) = r.best {
            bound = c.cost.total;
            out.best_label = Some(alt.label.clone());
            out.best = Some(c);
        }
    }
    out
}

/// The reference over alternatives: each enumerated exhaustively; `max_combinations` is
/// the budget for all of them together.
pub fn exhaustive_alternatives(
    m: &Matcher<'_>,
    alternatives: &[Alternative],
    opts: &ExhaustiveOptions,
) -> AlternativesOutcome {
    let mut out = AlternativesOutcome {
        best_label: None,
        best: None,
        per_alternative: vec![],
        stats: SearchStats::default(),
        stopped_at_cap: false,
    };
    let mut bound = f64::INFINITY;
    let started = Instant::now();
    let mut memo = Memo::default();
    for alt in alternatives {
        let left = opts
            .max_combinations
            .map(|c| c.saturating_sub(out.stats.combinations));
        let time_left = opts.time_limit.map(|t| t.saturating_sub(started.elapsed()));
        if left == Some(0) || time_left == Some(Duration::ZERO) {
            out.stopped_at_cap = true;
            break;
        }
        let o = ExhaustiveOptions {
            time_limit: time_left,
            ..opts.clone()
        };
        let (r, back) = exhaustive_bounded(m, &alt.requirement, &o, bound, left, memo);
        memo = back;
        out.stats.add(&r.stats);
        out.stopped_at_cap |= r.stopped_at_cap;
        out.per_alternative.push(summarize(&alt.label, &r));
        if let Some(c) = r.best {
            bound = c.cost.total;
            out.best_label = Some(alt.label.clone());
            out.best = Some(c);
        }
    }
    out
}
