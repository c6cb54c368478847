//! Service presence: a liveliness token per running service process and an `info`
//! queryable, so `skillmesh up` sees readiness and `skillmesh status` can ask details.

use crate::session::{Bus, BusError, Served};
use skillmesh_proto::keys;
use skillmesh_proto::service::ServiceInfo;
use skillmesh_proto::Empty;
use std::sync::Arc;

/// Held while the service runs; dropping it withdraws the service from the bus.
pub struct Presence {
    _token: zenoh::liveliness::LivelinessToken,
    _info: Served,
    pub instance: String,
}

/// Announces service `name`; `details` is asked on every `info` query (revision, jobs...).
pub async fn announce<F>(bus: &Bus, name: &str, details: F) -> Result<Presence, BusError>
where
    F: Fn() -> serde_json::Map<String, serde_json::Value> + Send + Sync + 'static,
{
    let instance =
        std::env::var("SKILLMESH_INSTANCE").unwrap_or_else(|_| format!("{}", std::process::id()));
    let details = Arc::new(details);
    let info = ServiceInfo {
        name: name.to_string(),
        instance: instance.clone(),
        version: env!("CARGO_PKG_VERSION").to_string(),
        pid: std::process::id(),
        details: Default::default(),
    };
    let served = bus
        .serve(
            &keys::service_info(name, &instance),
            move |_ctx, _req: Empty| {
                let mut info = info.clone();
                let details = details.clone();
                async move {
                    info.details = details();
                    Ok(info)
                }
            },
        )
        .await?;
    // The token goes last: whoever sees it can use the service.
    let token = bus.token(&keys::service_alive(name, &instance)).await?;
    Ok(Presence {
        _token: token,
        _info: served,
        instance,
    })
}
