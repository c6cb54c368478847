"""An independent client: follows skillmesh job events and queries the KB with nothing but
eclipse-zenoh and the published JSON schemas. Prints one JSON line per event it sees, and
the KB instance it was asked about, then exits when a job reaches a final state."""
import json
import sys
import threading

import zenoh

endpoint, instance = sys.argv[1], sys.argv[2]
conf = zenoh.Config()
conf.insert_json5("mode", '"client"')
conf.insert_json5("connect/endpoints", json.dumps([endpoint]))
conf.insert_json5("scouting/multicast/enabled", "false")
done = threading.Event()

with zenoh.open(conf) as session:
    for reply in session.get(f"skillmesh/kb/instance/{instance}", timeout=10.0):
        if reply.ok is not None:
            view = json.loads(reply.ok.payload.to_string())
            print(json.dumps({"kb_instance": view["id"], "v": view.get("v")}), flush=True)

    def on_event(sample):
        event = json.loads(sample.payload.to_string())
        print(json.dumps({"key": str(sample.key_expr), "event": event}), flush=True)
        if event.get("event") == "job" and event.get("state") in ("succeeded", "failed", "cancelled", "exception"):
            done.set()

    sub = session.declare_subscriber("skillmesh/executor/events/*", on_event)
    print(json.dumps({"ready": True}), flush=True)
    if not done.wait(timeout=120):
        print(json.dumps({"timeout": True}), flush=True)
        sys.exit(2)
