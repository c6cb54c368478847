//! `say SESSION A.wav ...`: each file to the voice service with dispatch, printing the
//! replies and the system lines of the session (manual end-to-end check).
use skillmesh_proto::dialogue::SystemUtterance;
use std::time::Duration;

#[tokio::main]
async fn main() -> anyhow::Result<()> {
    let mut args = std::env::args().skip(1);
    let session = args.next().expect("session");
    let ep = std::env::var("SKILLMESH_CONNECT")?;
    let bus = skillmesh_bus::Bus::open(&skillmesh_bus::BusConfig::client(&ep)).await?;
    let sys = bus
        .subscribe::<SystemUtterance>(&skillmesh_proto::keys::dialogue_system(&session))
        .await?;
    tokio::spawn(async move {
        while let Some(i) = sys.recv().await {
            if let Ok(u) = i.msg {
                println!(
                    "  system [{:?} awaiting={:?}] {}",
                    u.kind, u.awaiting_parameter, u.text
                );
            }
        }
    });
    for f in args {
        let r = skillmesh_voice_service::client::say_file(
            &bus,
            f.as_ref(),
            &session,
            Some("en"),
            Some("workbench"),
        )
        .await?;
        println!(
            "{f}: {} accepted={} conf={:.2} search={} {:.0}ms",
            r.text, r.accepted, r.confidence, r.search, r.decode_ms
        );
        tokio::time::sleep(Duration::from_secs(4)).await;
    }
    Ok(())
}
