//! Real Zenoh sessions on loopback: a router and clients, multicast off.

use serde::{Deserialize, Serialize};
use skillmesh_bus::{free_tcp_endpoint, Bus, BusConfig, BusError};
use skillmesh_proto::{ErrorCode, ErrorReply};
use std::time::Duration;

#[derive(Serialize, Deserialize, Debug, PartialEq)]
struct Ping {
    n: u32,
}

async fn mesh() -> (Bus, Bus, Bus) {
    let ep = free_tcp_endpoint();
    let router = Bus::open(&BusConfig::router(&ep)).await.unwrap();
    let a = Bus::open(&BusConfig::client(&ep)).await.unwrap();
    let b = Bus::open(&BusConfig::client(&ep)).await.unwrap();
    (router, a, b)
}

#[tokio::test(flavor = "multi_thread")]
async fn query_reaches_a_queryable_declared_later_and_errors_are_structured() {
    let (router, server, client) = mesh().await;
    // Ask before anyone serves: the helper retries until the queryable appears.
    let asking = {
        let client = client.clone();
        tokio::spawn(async move {
            client
                .query::<_, Ping>("test/double", &Ping { n: 21 }, Duration::from_secs(5))
                .await
        })
    };
    tokio::time::sleep(Duration::from_millis(300)).await;
    let _served = server
        .serve("test/double", |_ctx, req: Ping| async move {
            if req.n == 0 {
                Err(ErrorReply::invalid("n must not be zero").with_field("n"))
            } else {
                Ok(Ping { n: req.n * 2 })
            }
        })
        .await
        .unwrap();
    assert_eq!(asking.await.unwrap().unwrap(), Ping { n: 42 });

    let err = client
        .query::<_, Ping>("test/double", &Ping { n: 0 }, Duration::from_secs(2))
        .await
        .unwrap_err();
    let remote = err.remote().expect("a structured error");
    assert_eq!(remote.code, ErrorCode::Invalid);
    assert_eq!(remote.field.as_deref(), Some("n"));
    assert_eq!(remote.key.as_deref(), Some("test/double"));

    // Malformed JSON never reaches the handler and does not stop the service.
    let raw = client
        .session()
        .get("test/double")
        .payload("{not json")
        .await
        .unwrap();
    let reply = raw.recv_async().await.unwrap();
    let e = skillmesh_bus::decode::<ErrorReply>(&reply.result().unwrap_err().payload().to_bytes())
        .unwrap();
    assert_eq!(e.code, ErrorCode::BadRequest);
    assert!(e.message.contains("not valid JSON"), "{}", e.message);
    // A newer schema version is refused by name.
    let err = client
        .query::<_, Ping>(
            "test/double",
            &serde_json::json!({"v": 99, "n": 1}),
            Duration::from_secs(2),
        )
        .await;
    assert_eq!(
        err.unwrap_err().remote().unwrap().code,
        ErrorCode::UnsupportedVersion
    );
    assert_eq!(
        client
            .query::<_, Ping>("test/double", &Ping { n: 2 }, Duration::from_secs(2))
            .await
            .unwrap(),
        Ping { n: 4 }
    );
    // Dropping the handle stops serving: the key has nobody behind it any more.
    drop(_served);
    let err = client
        .query::<_, Ping>("test/double", &Ping { n: 2 }, Duration::from_millis(500))
        .await
        .unwrap_err();
    assert!(matches!(err, BusError::NoReply { .. }), "{err}");

    for b in [client, server, router] {
        b.close().await;
    }
}

#[tokio::test(flavor = "multi_thread")]
async fn nobody_serving_is_a_no_reply_error_after_the_deadline() {
    let (router, a, _b) = mesh().await;
    let start = std::time::Instant::now();
    let err = a
        .query::<_, Ping>("test/nobody", &Ping { n: 1 }, Duration::from_millis(400))
        .await
        .unwrap_err();
    assert!(matches!(err, BusError::NoReply { .. }), "{err}");
    assert!(start.elapsed() >= Duration::from_millis(400));
    a.close().await;
    router.close().await;
}

#[tokio::test(flavor = "multi_thread")]
async fn a_service_too_slow_to_answer_is_no_reply_not_an_error_answer() {
    // Zenoh ends a query whose time ran out with an error reply "Timeout" (the session's
    // own, or a router's): that is no answer, and callers treat the two differently (an
    // adapter that does not answer makes its robot unavailable).
    let (router, server, client) = mesh().await;
    let _served = server
        .serve("test/slow", |_ctx, req: Ping| async move {
            tokio::time::sleep(Duration::from_secs(3)).await;
            Ok(req)
        })
        .await
        .unwrap();
    // The queryable is declared and known to the router ...
    tokio::time::sleep(Duration::from_millis(300)).await;
    let err = client
        .query::<_, Ping>("test/slow", &Ping { n: 1 }, Duration::from_millis(500))
        .await
        .unwrap_err();
    // ... but it never answers in time.
    assert!(matches!(err, BusError::NoReply { .. }), "{err}");
    for b in [client, server, router] {
        b.close().await;
    }
}

#[tokio::test(flavor = "multi_thread")]
async fn publish_subscribe_and_liveliness() {
    let (router, a, b) = mesh().await;
    let sub = b.subscribe::<Ping>("test/events/**").await.unwrap();
    let token = a.token("test/alive/robot_1").await.unwrap();
    assert_eq!(
        b.wait_alive("test/alive/*", Duration::from_secs(3))
            .await
            .unwrap(),
        vec!["test/alive/robot_1"]
    );
    tokio::time::sleep(Duration::from_millis(200)).await;
    a.publish("test/events/x", &Ping { n: 7 }).await.unwrap();
    let got = sub.recv().await.unwrap();
    assert_eq!(got.key, "test/events/x");
    assert_eq!(got.msg.unwrap(), Ping { n: 7 });
    drop(token);
    let mut gone = false;
    for _ in 0..40 {
        if b.alive("test/alive/*", Duration::from_millis(200))
            .await
            .unwrap()
            .is_empty()
        {
            gone = true;
            break;
        }
        tokio::time::sleep(Duration::from_millis(50)).await;
    }
    assert!(gone, "the token disappears when dropped");
    for s in [a, b, router] {
        s.close().await;
    }
}
