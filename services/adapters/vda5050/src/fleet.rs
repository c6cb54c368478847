//! The vehicles and their brokers: one MQTT connection per broker (reconnecting with
//! back-off, resubscribing after every connect), what each vehicle last said (`state`,
//! `connection`, `factsheet`), and its health.

use crate::props::{parse_broker, NodeMap, Vehicle};
use crate::wire::{
    Action, BlockingType, Connection, ConnectionState, Factsheet, Header, InstantActions, Order,
    State,
};
use rumqttc::{AsyncClient, Event, MqttOptions, Packet, QoS};
use serde::Serialize;
use std::collections::{BTreeSet, HashMap};
use std::sync::{Arc, Mutex, RwLock};
use std::time::{Duration, Instant};
use tokio::sync::watch;

pub(crate) fn lock<T>(m: &Mutex<T>) -> std::sync::MutexGuard<'_, T> {
    m.lock().unwrap_or_else(|e| e.into_inner())
}

/// Turns true once, when the fleet closes.
#[derive(Clone)]
struct Shutdown(watch::Receiver<bool>);

impl Shutdown {
    async fn wait(&mut self) {
        let _ = self.0.wait_for(|s| *s).await;
    }
}

/// Timings of the MQTT side.
#[derive(Clone)]
pub struct LinkConfig {
    pub client_id: String,
    pub keep_alive: Duration,
    pub reconnect_min: Duration,
    pub reconnect_max: Duration,
    /// MQTT user name and password; `None`: anonymous.
    pub credentials: Option<(String, String)>,
}

/// Debug without the password.
impl std::fmt::Debug for LinkConfig {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("LinkConfig")
            .field("client_id", &self.client_id)
            .field("keep_alive", &self.keep_alive)
            .field("reconnect_min", &self.reconnect_min)
            .field("reconnect_max", &self.reconnect_max)
            .field("username", &self.credentials.as_ref().map(|c| &c.0))
            .finish()
    }
}

/// Whether the link is connected, and how many times it has connected.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct LinkStatus {
    pub connected: bool,
    pub connects: u64,
    /// When the last connect was acknowledged.
    pub connected_at: Option<Instant>,
}

/// One MQTT connection to one broker.
pub struct Link {
    pub url: String,
    client: AsyncClient,
    status: watch::Sender<LinkStatus>,
    /// Topic filters to (re)subscribe after every connect.
    filters: Mutex<BTreeSet<String>>,
}

impl Link {
    pub fn status(&self) -> LinkStatus {
        *self.status.borrow()
    }

    pub fn watch_status(&self) -> watch::Receiver<LinkStatus> {
        self.status.subscribe()
    }

    fn ensure_subscribed(&self, filter: String) {
        let new = lock(&self.filters).insert(filter.clone());
        if new && self.status().connected {
            if let Err(e) = self.client.try_subscribe(filter.clone(), QoS::AtLeastOnce) {
                tracing::warn!(broker = %self.url, topic = %filter, "subscribing: {e}");
            }
        }
    }

    /// Publishes once the link is connected (waits at most `wait`). QoS 0 as VDA 5050
    /// prescribes for `order` and `instantActions`: nothing is ever re-sent by MQTT.
    pub async fn publish(
        &self,
        topic: &str,
        payload: Vec<u8>,
        wait: Duration,
    ) -> Result<(), String> {
        let mut st = self.status.subscribe();
        match tokio::time::timeout(wait, st.wait_for(|s| s.connected)).await {
            Ok(Ok(_)) => {}
            _ => {
                return Err(format!(
                    "broker {} not connected for {:.1} s; `{topic}` not sent",
                    self.url,
                    wait.as_secs_f64()
                ))
            }
        }
        self.client
            .publish(topic, QoS::AtMostOnce, false, payload)
            .await
            .map_err(|e| format!("publishing on `{topic}` at broker {}: {e}", self.url))
    }
}

/// What a vehicle last said, with when it said it.
#[derive(Clone, Debug, Default)]
pub struct Seen {
    pub state: Option<Arc<State>>,
    pub state_at: Option<Instant>,
    /// Number of states received, so a waiter can tell a fresh one from the last.
    pub states: u64,
    pub connection: Option<ConnectionState>,
    pub connection_at: Option<Instant>,
    pub factsheet: Option<Arc<Factsheet>>,
}

/// Whether a vehicle may be driven.
#[derive(Clone, Debug, PartialEq)]
pub enum Health {
    /// No state yet: not served, not failed.
    Unknown(String),
    Ok,
    Fault(String),
}

impl Seen {
    pub fn health(&self, v: &Vehicle, timeout: Duration, now: Instant) -> Health {
        let conn_topic = v.topic("connection");
        let state_topic = v.topic("state");
        // A connection message newer than the last state rules (the last will arrives
        // after the vehicle's last state); a state after it means the vehicle is back.
        if let (Some(c), Some(at)) = (self.connection, self.connection_at) {
            let newer = self.state_at.is_none_or(|s| at >= s);
            if c != ConnectionState::Online && newer {
                let word = match c {
                    ConnectionState::ConnectionBroken => "CONNECTIONBROKEN",
                    ConnectionState::Offline => "OFFLINE",
                    ConnectionState::Online => "ONLINE",
                };
                return if self.state.is_some() {
                    Health::Fault(format!(
                        "vehicle {}/{} reported {word} on `{conn_topic}`",
                        v.manufacturer, v.serial_number
                    ))
                } else {
                    Health::Unknown(format!("vehicle is {word} (`{conn_topic}`)"))
                };
            }
        }
        let (Some(state), Some(at)) = (&self.state, self.state_at) else {
            return Health::Unknown(format!("no state on `{state_topic}` yet"));
        };
        let silent = now.saturating_duration_since(at);
        if silent > timeout {
            return Health::Fault(format!(
                "no state from vehicle {}/{} on `{state_topic}` for {:.1} s (timeout {:.1} s)",
                v.manufacturer,
                v.serial_number,
                silent.as_secs_f64(),
                timeout.as_secs_f64()
            ));
        }
        if let Some(e) = state.fatal() {
            return Health::Fault(format!("vehicle reports FATAL error {}", e.text()));
        }
        if !state.mode_ok() {
            return Health::Fault(format!(
                "vehicle is in operatingMode {} (needs AUTOMATIC or SEMIAUTOMATIC)",
                state.operating_mode
            ));
        }
        Health::Ok
    }
}

/// One vehicle the adapter follows.
pub struct Tracked {
    pub vehicle: RwLock<Vehicle>,
    pub link: Arc<Link>,
    seen: watch::Sender<Seen>,
    header_ids: Mutex<HashMap<&'static str, u64>>,
}

impl Tracked {
    pub fn vehicle(&self) -> Vehicle {
        self.vehicle
            .read()
            .unwrap_or_else(|e| e.into_inner())
            .clone()
    }

    pub fn seen(&self) -> Seen {
        self.seen.borrow().clone()
    }

    pub fn watch(&self) -> watch::Receiver<Seen> {
        self.seen.subscribe()
    }

    fn header(&self, topic: &'static str) -> Header {
        let v = self.vehicle();
        let mut ids = lock(&self.header_ids);
        let id = ids.entry(topic).or_insert(0);
        *id += 1;
        Header {
            header_id: *id,
            timestamp: crate::wire::timestamp_now(),
            version: v.version.clone(),
            manufacturer: v.manufacturer.clone(),
            serial_number: v.serial_number.clone(),
        }
    }

    /// Sends an order (once: the caller keeps the record of what it sent).
    pub async fn send_order(
        &self,
        order_id: &str,
        nodes: Vec<crate::wire::Node>,
        edges: Vec<crate::wire::Edge>,
        wait: Duration,
    ) -> Result<Order, String> {
        let order = Order {
            header: self.header("order"),
            order_id: order_id.to_string(),
            order_update_id: 0,
            nodes,
            edges,
        };
        let topic = self.vehicle().topic("order");
        self.link.publish(&topic, to_json(&order), wait).await?;
        tracing::info!(robot = %self.vehicle().robot, %topic, order = %order_id, "order sent");
        Ok(order)
    }

    /// Sends instant actions. The one place that knows vda-5050-lib 1.4.0's quirk.
    pub async fn send_instant(&self, actions: Vec<Action>, wait: Duration) -> Result<(), String> {
        let v = self.vehicle();
        let msg = InstantActions {
            header: self.header("instantActions"),
            actions,
        };
        let mut value = serde_json::to_value(&msg).map_err(|e| e.to_string())?;
        // QUIRK (vda-5050-lib 1.4.0, KB `vda_quirks: [instantActions-key]` only): that
        // library reads the array under the 1.1 name `instantActions` (fixed in 1.4.2).
        // The schema's `actions` is always sent; the old key is added beside it.
        if v.legacy_instant_actions_key {
            let actions = value["actions"].clone();
            value["instantActions"] = actions;
        }
        let topic = v.topic("instantActions");
        let types: Vec<&str> = msg.actions.iter().map(|a| a.action_type.as_str()).collect();
        self.link
            .publish(&topic, serde_json::to_vec(&value).unwrap_or_default(), wait)
            .await?;
        tracing::info!(robot = %v.robot, %topic, actions = ?types, "instant actions sent");
        Ok(())
    }

    /// Asks for a fresh `state` and, while none has come, the `factsheet` (2.0+). One
    /// action per message: vda-5050-lib 1.4.0 crashes on two instant actions in one.
    pub async fn request_state(&self, wait: Duration) -> Result<(), String> {
        let uid = uuid::Uuid::new_v4().simple().to_string();
        let state = Action::new(
            "stateRequest",
            format!("state-request-{uid}"),
            BlockingType::None,
        );
        self.send_instant(vec![state], wait).await?;
        if self.seen().factsheet.is_none() {
            let factsheet = Action::new(
                "factsheetRequest",
                format!("factsheet-request-{uid}"),
                BlockingType::None,
            );
            self.send_instant(vec![factsheet], wait).await?;
        }
        Ok(())
    }
}

fn to_json<T: Serialize>(msg: &T) -> Vec<u8> {
    serde_json::to_vec(msg).unwrap_or_default()
}

/// Every broker and every vehicle of one adapter process.
pub struct Fleet {
    config: LinkConfig,
    links: Mutex<HashMap<String, Arc<Link>>>,
    vehicles: RwLock<HashMap<String, Arc<Tracked>>>,
    nodes: RwLock<Arc<NodeMap>>,
    shutdown: (watch::Sender<bool>, watch::Receiver<bool>),
    tasks: Mutex<Vec<tokio::task::JoinHandle<()>>>,
}

impl Fleet {
    pub fn new(config: LinkConfig) -> Arc<Fleet> {
        let (tx, rx) = watch::channel(false);
        Arc::new(Fleet {
            config,
            links: Mutex::new(HashMap::new()),
            vehicles: RwLock::new(HashMap::new()),
            nodes: RwLock::new(Arc::new(NodeMap::default())),
            shutdown: (tx, rx),
            tasks: Mutex::new(Vec::new()),
        })
    }

    pub fn nodes(&self) -> Arc<NodeMap> {
        self.nodes.read().unwrap_or_else(|e| e.into_inner()).clone()
    }

    pub fn set_nodes(&self, nodes: NodeMap) {
        *self.nodes.write().unwrap_or_else(|e| e.into_inner()) = Arc::new(nodes);
    }

    pub fn get(&self, robot: &str) -> Option<Arc<Tracked>> {
        self.vehicles
            .read()
            .unwrap_or_else(|e| e.into_inner())
            .get(robot)
            .cloned()
    }

    pub fn robots(&self) -> Vec<String> {
        self.vehicles
            .read()
            .unwrap_or_else(|e| e.into_inner())
            .keys()
            .cloned()
            .collect()
    }

    /// Follows `vehicle` (robot `vehicle.robot`) on `broker`; an identity change
    /// re-registers it.
    pub fn track(self: &Arc<Self>, vehicle: Vehicle, broker: &str) -> Result<Arc<Tracked>, String> {
        if let Some(t) = self.get(&vehicle.robot) {
            if t.vehicle().key() == vehicle.key() && t.link.url == broker {
                // Same vehicle, other settings (timeout, actions...): keep what it said.
                if t.vehicle() != vehicle {
                    *t.vehicle.write().unwrap_or_else(|e| e.into_inner()) = vehicle;
                }
                return Ok(t);
            }
            self.untrack(&vehicle.robot);
        }
        {
            let vs = self.vehicles.read().unwrap_or_else(|e| e.into_inner());
            if let Some(other) = vs
                .values()
                .find(|t| t.vehicle().key() == vehicle.key() && t.link.url == broker)
            {
                return Err(format!(
                    "robot `{}`: vehicle {}/{} on `{}` is already robot `{}`",
                    vehicle.robot,
                    vehicle.manufacturer,
                    vehicle.serial_number,
                    vehicle.topic("#"),
                    other.vehicle().robot
                ));
            }
        }
        let link = self.link(broker).map_err(|e| {
            format!(
                "robot `{}`: {e} (KB property `{}`, else the adapter's `broker`)",
                vehicle.robot,
                crate::props::BROKER
            )
        })?;
        for sub in ["state", "connection", "factsheet"] {
            link.ensure_subscribed(vehicle.topic(sub));
        }
        let t = Arc::new(Tracked {
            vehicle: RwLock::new(vehicle.clone()),
            link,
            seen: watch::channel(Seen::default()).0,
            header_ids: Mutex::new(HashMap::new()),
        });
        self.vehicles
            .write()
            .unwrap_or_else(|e| e.into_inner())
            .insert(vehicle.robot.clone(), t.clone());
        tracing::info!(robot = %vehicle.robot, broker, topics = %vehicle.topic("+"), "following vehicle");
        Ok(t)
    }

    pub fn untrack(&self, robot: &str) {
        self.vehicles
            .write()
            .unwrap_or_else(|e| e.into_inner())
            .remove(robot);
    }

    fn link(self: &Arc<Self>, url: &str) -> Result<Arc<Link>, String> {
        if let Some(l) = lock(&self.links).get(url) {
            return Ok(l.clone());
        }
        let (host, port) = parse_broker(url)?;
        let n = lock(&self.links).len();
        let client_id = if n == 0 {
            self.config.client_id.clone()
        } else {
            format!("{}-{n}", self.config.client_id)
        };
        let mut opts = MqttOptions::new(client_id, host, port);
        opts.set_keep_alive(self.config.keep_alive.max(Duration::from_secs(1)));
        opts.set_clean_session(true);
        if let Some((user, password)) = &self.config.credentials {
            opts.set_credentials(user.clone(), password.clone());
        }
        opts.set_max_packet_size(1 << 20, 1 << 20);
        let (client, mut events) = AsyncClient::new(opts, 256);
        let link = Arc::new(Link {
            url: url.to_string(),
            client,
            status: watch::channel(LinkStatus::default()).0,
            filters: Mutex::new(BTreeSet::new()),
        });
        lock(&self.links).insert(url.to_string(), link.clone());
        let me = Arc::downgrade(self);
        let l = link.clone();
        let cfg = self.config.clone();
        let mut stop = Shutdown(self.shutdown.1.clone());
        let task = tokio::spawn(async move {
            let mut backoff = cfg.reconnect_min;
            // A broker that refuses us (wrong password, ACL) or is not there is said at
            // warn level, once per 30 s, not only at debug.
            let mut warned: Option<Instant> = None;
            loop {
                let ev = tokio::select! {
                    _ = stop.wait() => break,
                    ev = events.poll() => ev,
                };
                match ev {
                    Ok(Event::Incoming(Packet::ConnAck(_))) => {
                        backoff = cfg.reconnect_min;
                        warned = None;
                        // Connected first, then the filters: a filter added meanwhile
                        // (`ensure_subscribed`: insert, then look at `connected`) is either
                        // in this list or subscribed by its adder, never lost. (The other
                        // order lost the connection/factsheet topics of a vehicle tracked
                        // while the first connect came in: no last will, no ONLINE.)
                        l.status.send_modify(|s| {
                            s.connected = true;
                            s.connects += 1;
                            s.connected_at = Some(Instant::now());
                        });
                        let filters: Vec<String> = lock(&l.filters).iter().cloned().collect();
                        for f in &filters {
                            if let Err(e) = l.client.try_subscribe(f.clone(), QoS::AtLeastOnce) {
                                tracing::warn!(broker = %l.url, topic = %f, "subscribing: {e}");
                            }
                        }
                        tracing::info!(broker = %l.url, connects = l.status().connects, subscriptions = filters.len(), "connected to the MQTT broker");
                    }
                    Ok(Event::Incoming(Packet::Publish(p))) => {
                        let Some(fleet) = me.upgrade() else { break };
                        fleet.dispatch(&l, &p.topic, &p.payload);
                    }
                    Ok(_) => {}
                    Err(e) => {
                        if l.status().connected {
                            tracing::warn!(broker = %l.url, "lost the MQTT broker: {e}; reconnecting");
                        } else if warned.is_none_or(|t| t.elapsed() > Duration::from_secs(30)) {
                            warned = Some(Instant::now());
                            tracing::warn!(broker = %l.url, "cannot connect to the MQTT broker: {e}; retrying with back-off");
                        } else {
                            tracing::debug!(broker = %l.url, backoff_ms = backoff.as_millis() as u64, "MQTT connect failed: {e}");
                        }
                        l.status.send_modify(|s| s.connected = false);
                        tokio::select! {
                            _ = stop.wait() => break,
                            _ = tokio::time::sleep(backoff) => {}
                        }
                        backoff = (backoff * 2).min(cfg.reconnect_max);
                    }
                }
            }
            let _ = l.client.try_disconnect();
            // Give the DISCONNECT a moment to leave.
            let _ = tokio::time::timeout(Duration::from_millis(200), events.poll()).await;
            l.status.send_modify(|s| s.connected = false);
        });
        lock(&self.tasks).push(task);
        Ok(link)
    }

    /// Routes one incoming MQTT message to its vehicle; anything else is logged, never fatal.
    fn dispatch(&self, link: &Link, topic: &str, payload: &[u8]) {
        let parts: Vec<&str> = topic.split('/').collect();
        let [iface, _major, manufacturer, serial, sub] = parts[..] else {
            tracing::debug!(broker = %link.url, %topic, "ignoring a message on a foreign topic");
            return;
        };
        let tracked = {
            let vs = self.vehicles.read().unwrap_or_else(|e| e.into_inner());
            vs.values()
                .find(|t| {
                    let v = t.vehicle();
                    t.link.url == link.url
                        && v.interface_name == iface
                        && v.manufacturer == manufacturer
                        && v.serial_number == serial
                })
                .cloned()
        };
        let Some(t) = tracked else {
            tracing::debug!(broker = %link.url, %topic, "ignoring a message for a vehicle this adapter does not serve");
            return;
        };
        let v = t.vehicle();
        let span = tracing::info_span!("vehicle", robot = %v.robot);
        let _g = span.enter();
        let header_ok = |h: &Header| -> bool {
            if h.manufacturer != v.manufacturer || h.serial_number != v.serial_number {
                tracing::warn!(%topic, manufacturer = %h.manufacturer, serial = %h.serial_number, "ignoring a message whose header names another vehicle");
                return false;
            }
            true
        };
        let now = Instant::now();
        match sub {
            "state" => match serde_json::from_slice::<State>(payload) {
                Ok(s) if header_ok(&s.header) => t.seen.send_modify(|seen| {
                    seen.state = Some(Arc::new(s));
                    seen.state_at = Some(now);
                    seen.states += 1;
                }),
                Ok(_) => {}
                Err(e) => {
                    tracing::warn!(%topic, bytes = payload.len(), "malformed state ignored: {e}")
                }
            },
            "connection" => match serde_json::from_slice::<Connection>(payload) {
                Ok(c) if header_ok(&c.header) => {
                    tracing::info!(%topic, state = ?c.connection_state, "vehicle connection");
                    t.seen.send_modify(|seen| {
                        seen.connection = Some(c.connection_state);
                        seen.connection_at = Some(now);
                    })
                }
                Ok(_) => {}
                Err(e) => {
                    tracing::warn!(%topic, bytes = payload.len(), "malformed connection message ignored: {e}")
                }
            },
            "factsheet" => match serde_json::from_slice::<Factsheet>(payload) {
                Ok(f) if header_ok(&f.header) => {
                    tracing::info!(%topic, "factsheet received");
                    t.seen
                        .send_modify(|seen| seen.factsheet = Some(Arc::new(f)))
                }
                Ok(_) => {}
                Err(e) => {
                    tracing::warn!(%topic, bytes = payload.len(), "malformed factsheet ignored: {e}")
                }
            },
            other => tracing::debug!(%topic, "ignoring subtopic `{other}`"),
        }
    }

    /// Disconnects from every broker.
    pub async fn close(&self) {
        let _ = self.shutdown.0.send(true);
        let tasks: Vec<_> = std::mem::take(&mut *lock(&self.tasks));
        for t in tasks {
            let _ = tokio::time::timeout(Duration::from_secs(1), t).await;
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::wire::*;
    use serde_json::json;
    use skillmesh_adapter_sdk::RobotInfo;

    fn vehicle() -> Vehicle {
        Vehicle::of(
            &RobotInfo::new("amr_1", "Vda5050Vehicle", "storage")
                .with_property(crate::props::MANUFACTURER, json!("Acme"))
                .with_property(crate::props::SERIAL_NUMBER, json!("7")),
        )
        .unwrap()
    }

    fn state(mode: &str, errors: Value) -> Arc<State> {
        Arc::new(
            serde_json::from_value(json!({
                "headerId": 1, "timestamp": "2026-01-01T00:00:00.000Z", "version": "2.0.0",
                "manufacturer": "Acme", "serialNumber": "7", "orderId": "", "orderUpdateId": 0,
                "lastNodeId": "n1", "lastNodeSequenceId": 0, "nodeStates": [], "edgeStates": [],
                "driving": false, "actionStates": [], "operatingMode": mode, "errors": errors,
                "batteryState": {"batteryCharge": 80, "charging": false},
                "safetyState": {"eStop": "NONE", "fieldViolation": false}}))
            .unwrap(),
        )
    }

    use serde_json::Value;

    #[test]
    fn health_follows_state_connection_mode_errors_and_silence() {
        let v = vehicle();
        let t0 = Instant::now();
        let timeout = Duration::from_secs(3);
        let mut seen = Seen::default();
        assert!(matches!(seen.health(&v, timeout, t0), Health::Unknown(_)));
        seen.state = Some(state("AUTOMATIC", json!([])));
        seen.state_at = Some(t0);
        assert_eq!(seen.health(&v, timeout, t0), Health::Ok);
        // Silence past the timeout: lost, and the message names the topic.
        match seen.health(&v, timeout, t0 + Duration::from_secs(4)) {
            Health::Fault(e) => assert!(
                e.contains("uagv/v2/Acme/7/state") && e.contains("no state"),
                "{e}"
            ),
            h => panic!("{h:?}"),
        }
        // The last will after the last state: a fault; a state after it: back.
        seen.connection = Some(ConnectionState::ConnectionBroken);
        seen.connection_at = Some(t0 + Duration::from_millis(10));
        match seen.health(&v, timeout, t0 + Duration::from_millis(20)) {
            Health::Fault(e) => assert!(e.contains("CONNECTIONBROKEN"), "{e}"),
            h => panic!("{h:?}"),
        }
        seen.state_at = Some(t0 + Duration::from_millis(30));
        assert_eq!(
            seen.health(&v, timeout, t0 + Duration::from_millis(40)),
            Health::Ok
        );
        // FATAL errors and manual modes.
        seen.state = Some(state(
            "AUTOMATIC",
            json!([{"errorType": "batteryLowError", "errorLevel": "FATAL", "errorDescription": "battery low"}]),
        ));
        match seen.health(&v, timeout, t0 + Duration::from_millis(40)) {
            Health::Fault(e) => assert!(e.contains("batteryLowError: battery low"), "{e}"),
            h => panic!("{h:?}"),
        }
        seen.state = Some(state(
            "AUTOMATIC",
            json!([{"errorType": "orderError", "errorLevel": "WARNING"}]),
        ));
        assert_eq!(
            seen.health(&v, timeout, t0 + Duration::from_millis(40)),
            Health::Ok,
            "warnings are not faults"
        );
        seen.state = Some(state("MANUAL", json!([])));
        match seen.health(&v, timeout, t0 + Duration::from_millis(40)) {
            Health::Fault(e) => assert!(e.contains("MANUAL"), "{e}"),
            h => panic!("{h:?}"),
        }
        seen.state = Some(state("SEMIAUTOMATIC", json!([])));
        assert_eq!(
            seen.health(&v, timeout, t0 + Duration::from_millis(40)),
            Health::Ok
        );
    }
}
