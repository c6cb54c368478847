//! A live set of liveliness tokens: current ones first (history), then every change.
//! The executor follows robots with it, the planner asks it instead of querying per plan.

use crate::session::{Bus, BusError};
use std::collections::BTreeSet;
use std::sync::{Arc, Mutex};
use zenoh::sample::SampleKind;

/// Tokens alive under one key expression, kept current by a background task.
#[derive(Clone)]
pub struct AliveSet {
    keys: Arc<Mutex<BTreeSet<String>>>,
    _task: Arc<tokio::task::JoinHandle<()>>,
}

impl AliveSet {
    /// Follows `key_expr`; `on_change(key, alive)` is called on every appearance and loss.
    pub async fn follow(
        bus: &Bus,
        key_expr: &str,
        on_change: impl Fn(&str, bool) + Send + 'static,
    ) -> Result<AliveSet, BusError> {
        let sub = bus.watch_alive(key_expr).await?;
        let keys: Arc<Mutex<BTreeSet<String>>> = Arc::default();
        let k = keys.clone();
        let task = tokio::spawn(async move {
            while let Ok(sample) = sub.recv_async().await {
                let key = sample.key_expr().to_string();
                let alive = sample.kind() == SampleKind::Put;
                let changed = {
                    let mut set = k.lock().unwrap();
                    if alive {
                        set.insert(key.clone())
                    } else {
                        set.remove(&key)
                    }
                };
                if changed {
                    on_change(&key, alive);
                }
            }
        });
        Ok(AliveSet {
            keys,
            _task: Arc::new(task),
        })
    }

    pub fn contains(&self, key: &str) -> bool {
        self.keys.lock().unwrap().contains(key)
    }

    pub fn keys(&self) -> BTreeSet<String> {
        self.keys.lock().unwrap().clone()
    }
}
