//! The `RobotDriver` of VDA 5050 vehicles: skills become orders and node actions,
//! cancel becomes `cancelOrder`, and the vehicle's `state` decides how a command ends.

use crate::fleet::{lock, Fleet, Health, Seen, Tracked};
use crate::props::{NodeMap, NodeSpec, Vehicle, SKILL_DURATIONS_S, SPEED_MPS};
use crate::wire::{Action, ActionStatus, BlockingType, Edge, Node, NodePosition, State};
use serde_json::Value;
use skillmesh_adapter_sdk::{number, outcomes, Execution, Outcome, RobotCtx, RobotDriver};
use skillmesh_proto::robot::{CommandRequest, RobotAction};
use std::collections::{HashMap, HashSet};
use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::Arc;
use std::time::{Duration, Instant};
use uuid::Uuid;

/// The outcome of a command whose vehicle stopped being served under it (FATAL error,
/// operating mode, last will / `OFFLINE`, state silence, broker unreachable): the
/// executor's word for a robot that vanished. It is a fault, not a reported outcome, so
/// the executor re-plans the rest of the job without the vehicle instead of taking the
/// task's `navigation_error`/`error` transition (which is for failures the vehicle
/// reports about the order itself: a rejected order, a FAILED action, a wrong end node).
pub const ROBOT_LOST: &str = "robot_lost";

/// How long the driver waits for what.
#[derive(Clone, Debug)]
pub struct Timing {
    /// A vehicle silent for longer is lost (a robot's `vda_state_timeout_s` wins).
    pub state_timeout: Duration,
    /// An order the vehicle's state does not show by then failed (or, after a broker
    /// outage that provably swallowed it, is sent once more).
    pub accept_timeout: Duration,
    /// How long a `cancelOrder` may take to be confirmed.
    pub cancel_timeout: Duration,
    /// How long a message waits for a disconnected broker.
    pub publish_wait: Duration,
    /// m/s for estimates when neither factsheet nor KB give a speed.
    pub default_speed_mps: f64,
}

/// One VDA 5050 action: its type and parameters.
#[derive(Clone, Debug, PartialEq)]
pub struct NodeAction {
    pub action_type: String,
    pub params: Vec<(String, Value)>,
}

/// What one skill means for a vehicle: where to go, what to do there, how far it is.
#[derive(Clone, Debug, PartialEq)]
pub struct Step {
    pub target: NodeSpec,
    pub action: Option<NodeAction>,
    pub distance_m: f64,
    pub work_s: f64,
}

pub struct VdaDriver {
    fleet: Arc<Fleet>,
    timing: Timing,
    /// Outcomes by command id, kept across a robot's removal and re-adding (a fault), so
    /// a command id runs at most once in this process.
    done: std::sync::Mutex<HashMap<Uuid, Outcome>>,
    /// Order ids sent, so none goes out twice.
    sent: std::sync::Mutex<HashSet<String>>,
    closing: AtomicBool,
}

/// A KB property of the action's object (plain or `Declarer.`-qualified name).
fn object_property<'a>(action: &'a RobotAction, name: &str) -> Option<&'a Value> {
    let props = match action.inputs.get("object").and_then(Value::as_str) {
        Some(id) => action.objects.get(id)?,
        None if action.objects.len() == 1 => action.objects.values().next()?,
        None => return None,
    };
    props
        .iter()
        .find(|(k, _)| *k == name || k.strip_suffix(name).is_some_and(|p| p.ends_with('.')))
        .map(|(_, v)| v)
}

fn object_weight_g(action: &RobotAction) -> Option<f64> {
    object_property(action, "weight_g").and_then(number)
}

/// The KB says the object is on this robot already (a `grab` put it there): for a
/// vehicle, picking a load and stowing it are one and the same `pick`, and a second
/// `pick` fails on the vehicle ("load already picked").
fn carried_by(action: &RobotAction, robot: &str) -> bool {
    object_property(action, "location").and_then(Value::as_str) == Some(robot)
}

fn is_place(action: &RobotAction) -> bool {
    action
        .inputs
        .get("mode")
        .and_then(Value::as_str)
        .is_some_and(|m| m.trim_matches(|c| c == '\'' || c == '"') == "place")
}

fn position(n: &NodeSpec, v: &Vehicle) -> NodePosition {
    NodePosition {
        x: n.x,
        y: n.y,
        theta: n.theta,
        allowed_deviation_x_y: n.deviation_xy,
        allowed_deviation_theta: None,
        map_id: n.map_id.clone().unwrap_or_else(|| v.map_id.clone()),
    }
}

/// The order's first node: where the vehicle is (its `lastNodeId`, at its reported
/// position, else at the KB node of that id).
fn start_node(state: &State, nodes: &NodeMap, v: &Vehicle) -> Node {
    let id = if state.last_node_id.is_empty() {
        "skillmesh-start".to_string()
    } else {
        state.last_node_id.clone()
    };
    let pos = state
        .agv_position
        .as_ref()
        .filter(|p| p.position_initialized)
        .map(|p| NodePosition {
            x: p.x,
            y: p.y,
            theta: None,
            allowed_deviation_x_y: None,
            allowed_deviation_theta: None,
            map_id: p.map_id.clone(),
        })
        .or_else(|| {
            nodes
                .location_of(&id)
                .and_then(|l| nodes.node(l))
                .map(|n| position(n, v))
        });
    Node {
        node_id: id,
        sequence_id: 0,
        released: true,
        node_position: pos,
        actions: Vec::new(),
    }
}

impl VdaDriver {
    pub fn new(fleet: Arc<Fleet>, timing: Timing) -> Self {
        Self {
            fleet,
            timing,
            done: Default::default(),
            sent: Default::default(),
            closing: AtomicBool::new(false),
        }
    }

    pub fn fleet(&self) -> &Arc<Fleet> {
        &self.fleet
    }

    /// Running commands end without cancelling the vehicle's order from now on.
    pub fn set_closing(&self) {
        self.closing.store(true, Ordering::SeqCst);
    }

    /// Orders this process sent (order id = command id).
    pub fn orders_sent(&self) -> usize {
        lock(&self.sent).len()
    }

    pub fn timeout_of(&self, v: &Vehicle) -> Duration {
        v.state_timeout.unwrap_or(self.timing.state_timeout)
    }

    pub fn health(&self, t: &Tracked) -> Health {
        let v = t.vehicle();
        match t.seen().health(&v, self.timeout_of(&v), Instant::now()) {
            // Silence while the broker is away: say where the problem is.
            Health::Fault(e) if !t.link.status().connected => {
                Health::Fault(format!("{e}; broker {} is unreachable", t.link.url))
            }
            h => h,
        }
    }

    fn tracked(&self, robot: &str) -> Result<Arc<Tracked>, String> {
        self.fleet.get(robot).ok_or_else(|| {
            format!("robot `{robot}` is not a VDA 5050 vehicle this adapter follows")
        })
    }

    /// The VDA 5050 action of a skill (none for `move`).
    pub fn node_action(
        &self,
        ctx: &RobotCtx,
        v: &Vehicle,
        seen: &Seen,
        target: &NodeSpec,
        action: &RobotAction,
    ) -> Result<Option<NodeAction>, String> {
        let skill = action.skill.as_str();
        let predefined = match skill {
            "move" => return Ok(None),
            "grab" if is_place(action) => Some("drop"),
            "store" if carried_by(action, &ctx.robot.id) => return Ok(None),
            "grab" | "store" => Some("pick"),
            "place" => Some("drop"),
            _ => None,
        };
        if let Some(t) = predefined {
            return Ok(Some(NodeAction {
                action_type: t.to_string(),
                params: vec![
                    (
                        "stationType".into(),
                        Value::String(target.station_type.clone()),
                    ),
                    ("loadType".into(), Value::String(v.load_type.clone())),
                ],
            }));
        }
        if let Some(t) = v.skill_actions.get(skill) {
            return Ok(Some(NodeAction {
                action_type: t.clone(),
                params: Vec::new(),
            }));
        }
        if seen
            .factsheet
            .as_ref()
            .is_some_and(|f| f.node_action(skill))
        {
            return Ok(Some(NodeAction {
                action_type: skill.to_string(),
                params: Vec::new(),
            }));
        }
        Err(format!(
            "{} has no VDA 5050 action for skill `{skill}` (map it in KB property `{}` or list it in the vehicle's factsheet agvActions)",
            ctx.robot.id,
            crate::props::SKILL_ACTIONS
        ))
    }

    /// Plans one action for a vehicle standing at `from` (a KB location).
    pub fn step(
        &self,
        ctx: &RobotCtx,
        v: &Vehicle,
        seen: &Seen,
        from: &str,
        action: &RobotAction,
    ) -> Result<Step, String> {
        let nodes = self.fleet.nodes();
        let target = nodes.node(&action.location).ok_or_else(|| {
            format!(
                "location `{}` is no VDA 5050 node for {}: the KB location needs `x` and `y` (and may set `{}`)",
                action.location,
                ctx.robot.id,
                crate::props::NODE_ID
            )
        })?;
        let map = target.map_id.as_deref().unwrap_or(&v.map_id);
        if let Some(p) = seen.state.as_ref().and_then(|s| s.agv_position.as_ref()) {
            if p.position_initialized && p.map_id != map {
                return Err(format!(
                    "{} is on map `{}`; location `{}` is on map `{map}` (KB property `{}`)",
                    ctx.robot.id,
                    p.map_id,
                    action.location,
                    crate::props::MAP_ID
                ));
            }
        }
        let act = self.node_action(ctx, v, seen, target, action)?;
        let distance_m = if from == action.location {
            0.0
        } else if let Some(f) = nodes.node(from) {
            ((f.x - target.x).powi(2) + (f.y - target.y).powi(2)).sqrt()
        } else if let Some(p) = seen.state.as_ref().and_then(|s| s.agv_position.clone()) {
            ((p.x - target.x).powi(2) + (p.y - target.y).powi(2)).sqrt()
        } else {
            return Err(format!(
                "{} cannot plan from `{from}`: no VDA 5050 node and no vehicle position",
                ctx.robot.id
            ));
        };
        let work_s = match &act {
            None => 0.0,
            Some(_) => ctx
                .robot
                .property(SKILL_DURATIONS_S)
                .and_then(|d| d.get(&action.skill))
                .and_then(number)
                .unwrap_or(6.0),
        };
        Ok(Step {
            target: target.clone(),
            action: act,
            distance_m,
            work_s,
        })
    }

    fn speed(&self, ctx: &RobotCtx, seen: &Seen) -> f64 {
        seen.factsheet
            .as_ref()
            .and_then(|f| f.physical_parameters.as_ref())
            .map(|p| p.speed_max)
            .filter(|s| *s > 0.0)
            .or_else(|| ctx.robot.number(SPEED_MPS).filter(|s| *s > 0.0))
            .unwrap_or(self.timing.default_speed_mps)
    }

    async fn drive(&self, ctx: &RobotCtx, cmd: &CommandRequest, run: &Execution) -> Outcome {
        let robot = ctx.robot.id.as_str();
        let kind = if cmd.action.skill == "move" {
            outcomes::NAVIGATION_ERROR
        } else {
            outcomes::ERROR
        };
        let t = match self.tracked(robot) {
            Ok(t) => t,
            Err(e) => return Outcome::failed(outcomes::ERROR, e),
        };
        if let Health::Fault(e) | Health::Unknown(e) = self.health(&t) {
            return Outcome::failed(ROBOT_LOST, e);
        }
        let v = t.vehicle();
        let seen = t.seen();
        let Some(state) = seen.state.clone() else {
            return Outcome::failed(ROBOT_LOST, format!("no state from {robot} yet"));
        };
        let step = match self.step(ctx, &v, &seen, &ctx.robot.location, &cmd.action) {
            Ok(s) => s,
            Err(e) => return Outcome::failed(kind, e),
        };
        let order_id = cmd.command_id.to_string();
        let target_id = step.target.node_id.clone();
        let target_location = step.target.location.clone();
        let action = step.action.as_ref().map(|a| {
            let mut act = Action::new(
                &a.action_type,
                format!("{order_id}-{}", a.action_type),
                BlockingType::Hard,
            );
            for (k, val) in &a.params {
                act = act.param(k, val.clone());
            }
            act
        });
        let action_id = action.as_ref().map(|a| a.action_id.clone());
        // After the adapter's own restart the vehicle may already run this command's order.
        let already = state.order_id == order_id;
        // At the target: its last node, and (when it reports a position) within the
        // node's deviation range — after a cancelled drive it is between nodes.
        let near = |p: &crate::wire::AgvPosition| {
            let d = ((p.x - step.target.x).powi(2) + (p.y - step.target.y).powi(2)).sqrt();
            d <= step.target.deviation_xy.unwrap_or(0.5)
        };
        let at_target =
            state.last_node_id == target_id && state.agv_position.as_ref().is_none_or(near);
        if !already && action.is_none() && at_target && state.node_states.is_empty() {
            return Outcome::success().at(target_location);
        }
        let nodes = self.fleet.nodes();
        let mut target = Node {
            node_id: target_id.clone(),
            sequence_id: 0,
            released: true,
            node_position: Some(position(&step.target, &v)),
            actions: action.into_iter().collect(),
        };
        let (order_nodes, order_edges) = if at_target {
            (vec![target], Vec::new())
        } else {
            let start = start_node(&state, &nodes, &v);
            target.sequence_id = 2;
            let edge = Edge {
                edge_id: format!("{}--{}", start.node_id, target_id),
                sequence_id: 1,
                released: true,
                start_node_id: start.node_id.clone(),
                end_node_id: target_id.clone(),
                max_speed: None,
                actions: Vec::new(),
            };
            (vec![start, target], vec![edge])
        };
        let edges_total = order_edges.len();
        let mut sent_at = Instant::now();
        let connects_at_send = t.link.status().connects;
        if !already {
            if !lock(&self.sent).insert(order_id.clone()) {
                return Outcome::failed(
                    outcomes::ERROR,
                    format!("order {order_id} was sent before; it is not sent twice"),
                );
            }
            if let Err(e) = t
                .send_order(
                    &order_id,
                    order_nodes.clone(),
                    order_edges.clone(),
                    self.timing.publish_wait,
                )
                .await
            {
                return Outcome::failed(ROBOT_LOST, e);
            }
            sent_at = Instant::now();
        } else {
            tracing::info!(order = %order_id, "the vehicle already runs this command's order; following it");
        }
        let mut resent = false;
        let mut accepted = already;
        let mut cancel: Option<(String, Instant)> = None;
        let mut seen_rx = t.watch();
        let mut tick = tokio::time::interval(Duration::from_millis(100));
        loop {
            tokio::select! {
                _ = seen_rx.changed() => {}
                _ = tick.tick() => {}
                _ = run.cancelled(), if cancel.is_none() => {}
            }
            if let Health::Fault(e) | Health::Unknown(e) = self.health(&t) {
                return Outcome::failed(ROBOT_LOST, e);
            }
            if run.is_cancelled() && cancel.is_none() {
                if self.closing.load(Ordering::SeqCst) {
                    return Outcome::failed(
                        outcomes::ERROR,
                        format!("the adapter shut down; order {order_id} left to the vehicle"),
                    );
                }
                let cid = format!("cancel-{order_id}");
                let msg = Action::new("cancelOrder", cid.clone(), BlockingType::Hard);
                if let Err(e) = t.send_instant(vec![msg], self.timing.publish_wait).await {
                    return Outcome::failed(
                        outcomes::CANCELLED,
                        format!("cancelOrder not sent: {e}"),
                    );
                }
                cancel = Some((cid, Instant::now()));
                continue;
            }
            let seen = t.seen();
            let Some(state) = seen.state.clone() else {
                continue;
            };
            let here = nodes.location_of(&state.last_node_id).map(str::to_string);
            let stopped = |o: Outcome| match &here {
                Some(l) => o.at(l.clone()),
                None => o,
            };
            if let Some((cid, at)) = &cancel {
                match state.action(cid).map(|a| a.action_status) {
                    Some(ActionStatus::Finished) => {
                        return stopped(Outcome::failed(
                            outcomes::CANCELLED,
                            format!("the vehicle confirmed cancelOrder of order {order_id}"),
                        ))
                    }
                    Some(ActionStatus::Failed) => {
                        return stopped(Outcome::failed(
                            outcomes::CANCELLED,
                            format!("the vehicle refused cancelOrder of order {order_id}"),
                        ))
                    }
                    _ if at.elapsed() > self.timing.cancel_timeout => {
                        return stopped(Outcome::failed(
                            outcomes::CANCELLED,
                            format!(
                                "the vehicle did not confirm cancelOrder within {:.1} s",
                                self.timing.cancel_timeout.as_secs_f64()
                            ),
                        ))
                    }
                    _ => continue,
                }
            }
            if let Some(e) = state
                .errors
                .iter()
                .find(|e| e.references("orderId", &order_id))
            {
                return Outcome::failed(
                    kind,
                    format!("vehicle rejected order {order_id}: {}", e.text()),
                );
            }
            if state.order_id == order_id {
                if !accepted {
                    tracing::info!(order = %order_id, ms = sent_at.elapsed().as_millis() as u64, "order accepted by the vehicle");
                }
                accepted = true;
            }
            if !accepted {
                if sent_at.elapsed() > self.timing.accept_timeout {
                    // The vehicle always reports its last order's id; a different one after
                    // a reconnect means the order never reached it (lost with the broker).
                    // Broker away: wait; the vehicle's silence ends this if it lasts.
                    let link = t.link.status();
                    if !link.connected {
                        continue;
                    }
                    // Anything MQTT still had queued went out right after the reconnect,
                    // so a state a second later that still shows another order is proof
                    // that the order was lost.
                    let since = link
                        .connected_at
                        .filter(|_| link.connects > connects_at_send);
                    let proof = since.is_some_and(|c| {
                        c.elapsed() > Duration::from_secs(1)
                            && seen
                                .state_at
                                .is_some_and(|s| s > c + Duration::from_secs(1))
                    });
                    if since.is_some() && !proof && !resent {
                        continue;
                    }
                    if proof && !resent {
                        tracing::warn!(order = %order_id, vehicle_order = %state.order_id, "order lost in a broker outage (the vehicle never saw it); sending it once more");
                        if let Err(e) = t
                            .send_order(
                                &order_id,
                                order_nodes.clone(),
                                order_edges.clone(),
                                self.timing.publish_wait,
                            )
                            .await
                        {
                            return Outcome::failed(ROBOT_LOST, e);
                        }
                        resent = true;
                        sent_at = Instant::now();
                        continue;
                    }
                    return Outcome::failed(
                        kind,
                        format!(
                            "the vehicle did not take order {order_id} within {:.1} s (its state shows order `{}`)",
                            self.timing.accept_timeout.as_secs_f64(),
                            state.order_id
                        ),
                    );
                }
                continue;
            }
            let act = action_id.as_ref().and_then(|a| state.action(a));
            if let Some(a) = act {
                if a.action_status == ActionStatus::Failed {
                    let why = state
                        .errors
                        .iter()
                        .find(|e| e.references("actionId", &a.action_id))
                        .map(|e| e.text())
                        .or(a.result_description.clone())
                        .unwrap_or_else(|| "no reason given".into());
                    return stopped(Outcome::failed(
                        outcomes::ERROR,
                        format!(
                            "{} failed on the vehicle: {why}",
                            a.action_type.as_deref().unwrap_or("action")
                        ),
                    ));
                }
            }
            let action_done = action_id.is_none()
                || act.is_some_and(|a| a.action_status == ActionStatus::Finished);
            let edges_left = state.edge_states.len().min(edges_total);
            let driven = if edges_total == 0 {
                1.0
            } else {
                (edges_total - edges_left) as f64 / edges_total as f64
            };
            let p = if action_id.is_some() {
                0.8 * driven + if action_done { 0.2 } else { 0.0 }
            } else {
                driven
            };
            run.progress(p.min(0.99));
            let order_over = state.node_states.is_empty() && state.edge_states.is_empty();
            if order_over && state.last_node_id == target_id && action_done {
                return Outcome::success().at(target_location);
            }
            if order_over && state.last_node_id != target_id && !state.driving {
                return stopped(Outcome::failed(
                    kind,
                    format!(
                        "the vehicle ended order {order_id} at node `{}`, not at `{target_id}`",
                        state.last_node_id
                    ),
                ));
            }
        }
    }
}

impl RobotDriver for VdaDriver {
    async fn check(&self, ctx: &RobotCtx, action: &RobotAction) -> Result<(), String> {
        let t = self.tracked(&ctx.robot.id)?;
        if let Health::Fault(e) | Health::Unknown(e) = self.health(&t) {
            return Err(e);
        }
        let v = t.vehicle();
        let seen = t.seen();
        let step = self.step(ctx, &v, &seen, &ctx.robot.location, action)?;
        if let Some(s) = &seen.state {
            let charge = s.battery_state.battery_charge;
            if charge < v.min_battery_pct && !s.battery_state.charging {
                return Err(format!(
                    "{} has {charge:.0} % battery (below {:.0} %)",
                    ctx.robot.id, v.min_battery_pct
                ));
            }
        }
        if step
            .action
            .as_ref()
            .is_some_and(|a| a.action_type == "pick")
        {
            let limit_kg = seen
                .factsheet
                .as_ref()
                .and_then(|f| f.type_specification.as_ref())
                .map(|t| t.max_load_mass)
                .filter(|m| *m > 0.0);
            if let (Some(w), Some(kg)) = (object_weight_g(action), limit_kg) {
                if w > kg * 1000.0 {
                    return Err(format!(
                        "the load weighs {w:.0} g; {} carries at most {:.0} g (factsheet maxLoadMass)",
                        ctx.robot.id,
                        kg * 1000.0
                    ));
                }
            }
        }
        Ok(())
    }

    async fn estimate(
        &self,
        ctx: &RobotCtx,
        from: &str,
        actions: &[RobotAction],
    ) -> Result<f64, String> {
        let t = self.tracked(&ctx.robot.id)?;
        let v = t.vehicle();
        let seen = t.seen();
        let speed = self.speed(ctx, &seen);
        let mut at = from.to_string();
        let mut total = 0.0;
        for a in actions {
            let step = self.step(ctx, &v, &seen, &at, a)?;
            total += step.distance_m / speed + step.work_s;
            at = a.location.clone();
        }
        Ok(total)
    }

    async fn execute(&self, ctx: &RobotCtx, command: &CommandRequest, run: Execution) -> Outcome {
        if let Some(o) = lock(&self.done).get(&command.command_id) {
            tracing::info!("command id already executed by this adapter; its outcome is returned");
            return o.clone();
        }
        let started = Instant::now();
        let out = self.drive(ctx, command, &run).await;
        tracing::info!(outcome = %out.outcome, message = ?out.message, ms = started.elapsed().as_millis() as u64, "vehicle command ended");
        lock(&self.done).insert(command.command_id, out.clone());
        out
    }
}
