#!/usr/bin/env python3
"""A skillmesh robot adapter in Python, written from the published message shapes alone.

It simulates one robot of one type (a conveyor, a second drone, ...) and serves it on
the skillmesh bus exactly like the Rust adapter SDK does:

  liveliness  skillmesh/robot/{id}/alive            (one per robot)
  liveliness  skillmesh/adapter/{type}/{instance}   (one per adapter process)
  queryable   skillmesh/robot/{id}/check     CheckRequest    -> CheckReply
  queryable   skillmesh/robot/{id}/estimate  EstimateRequest -> EstimateReply
  queryable   skillmesh/robot/{id}/assess    AssessRequest   -> AssessReply (the planner's
                                             checks and estimates for this robot, batched)
  queryable   skillmesh/robot/{id}/command   CommandRequest  -> CommandReply
  queryable   skillmesh/robot/{id}/cancel    CancelRequest   -> CommandReply (stop it)
  queryable   skillmesh/robot/{id}/state     {}              -> RobotState
  queryable   skillmesh/robot/{id}/inject    InjectFailure   -> InjectReply
  queryable   skillmesh/robot/{id}/log       {}              -> CommandLog
  publishes   skillmesh/robot/{id}/outcome   CommandEvent (running + progress, then done)
  publishes   skillmesh/robot/{id}/state     RobotState when it changes

Every payload is JSON with "v": 1. Errors are ErrorReply JSON sent with reply_err:
{"v": 1, "code": "bad_request", "message": "...", "field": "...", "key": "..."}.
The message shapes are proto-schemas/src/robot.rs and envelope.rs (JSON Schemas under
proto-schemas/schemas/).

Example:
  python3 adapter.py --connect tcp/127.0.0.1:7447 --robot-id conveyor_1 \
      --robot-type Conveyor --location shipping --skill store=4 --skill place=2
"""

import argparse
import json
import random
import signal
import sys
import threading
import time
import uuid

import zenoh

SCHEMA_VERSION = 1
JSON = zenoh.Encoding.APPLICATION_JSON


# --- wire helpers -----------------------------------------------------------------------

class BadRequest(Exception):
    """A request that cannot be served; becomes an ErrorReply."""

    def __init__(self, code, message, field=None):
        super().__init__(message)
        self.code, self.message, self.field = code, message, field


def encode(msg):
    return json.dumps({"v": SCHEMA_VERSION, **msg}).encode()


def decode(payload):
    """Bytes -> dict, with the envelope rules of the Rust bus: empty means {}, a newer
    schema version is refused by name."""
    if not payload:
        return {}
    try:
        value = json.loads(payload)
    except (ValueError, UnicodeDecodeError) as e:
        raise BadRequest("bad_request", f"payload is not valid JSON: {e}")
    if value is None:
        return {}
    if not isinstance(value, dict):
        raise BadRequest("bad_request", "payload does not match the message: expected a JSON object")
    v = value.get("v", SCHEMA_VERSION)
    if not isinstance(v, int) or isinstance(v, bool):
        raise BadRequest("bad_request", "`v` must be a schema version number", "v")
    if v > SCHEMA_VERSION:
        raise BadRequest("unsupported_version",
                         f"message schema version {v} is newer than this service's {SCHEMA_VERSION}", "v")
    return value


def need(msg, field, kind, where=""):
    """A required field of a given JSON type."""
    path = f"{where}{field}"
    if field not in msg:
        raise BadRequest("bad_request", f"payload does not match the message: missing field `{path}`", path)
    value = msg[field]
    ok = isinstance(value, kind) and not (kind in (int, float, (int, float)) and isinstance(value, bool))
    if not ok:
        raise BadRequest("bad_request", f"payload does not match the message: `{path}` has the wrong type", path)
    return value


def opt(msg, field, kind, default, where=""):
    if msg.get(field) is None:
        return default
    return need(msg, field, kind, where)


def parse_action(a, where):
    if not isinstance(a, dict):
        raise BadRequest("bad_request", f"payload does not match the message: `{where}` must be an object", where)
    return {
        "skill": need(a, "skill", str, where + "."),
        "location": need(a, "location", str, where + "."),
        "inputs": opt(a, "inputs", dict, {}, where + "."),
        "objects": opt(a, "objects", dict, {}, where + "."),
    }


def parse_uuid(msg, field):
    s = need(msg, field, str)
    try:
        return str(uuid.UUID(s))
    except ValueError:
        raise BadRequest("bad_request", f"payload does not match the message: `{field}` is not a UUID", field)


# --- the simulated robot ----------------------------------------------------------------

class Robot:
    """One simulated robot: skills with durations, where it may use them, a payload limit,
    optional travel between mapped locations. One command at a time; command ids are
    idempotent; failures can be injected."""

    def __init__(self, args, publish):
        self.id = args.robot_id
        self.type = args.robot_type
        self.location = args.location
        self.skills = dict(args.skill or [("store", 5.0)])
        self.locations = args.locations or [args.location]
        self.max_payload_g = args.max_payload_g
        self.speed_mps = args.speed_mps
        self.map = dict(args.map or [])
        self.sim_speed = args.sim_speed
        self.publish = publish
        self.lock = threading.Lock()
        self.current = None
        self.commands = {}          # command id -> state dict ({"state": ..., ...})
        self.log = []               # executed ids, each once
        self.pending_failures = []  # outcomes for the next commands
        self.failure_probability = (None, 0.0)
        self.rng = random.Random(args.seed)
        self.closing = False
        self.stop = {}              # running command id -> why it was asked to stop

    # state and shapes
    def state(self):
        s = {"robot": self.id, "robot_type": self.type, "location": self.location,
             "busy": self.current is not None, "commands_executed": len(self.log)}
        if self.current is not None:
            s["current_command"] = self.current
        return s

    def distance(self, a, b):
        if a == b:
            return 0.0
        if a not in self.map or b not in self.map:
            return None
        (ax, ay), (bx, by) = self.map[a], self.map[b]
        return ((ax - bx) ** 2 + (ay - by) ** 2) ** 0.5

    def plan(self, frm, action):
        """Nominal seconds of one action from `frm`, or raise ValueError(reason)."""
        skill, loc = action["skill"], action["location"]
        if skill not in self.skills:
            raise ValueError(f"{self.id} has no `{skill}` skill")
        if loc not in self.locations:
            raise ValueError(f"{self.id} cannot {skill} at `{loc}`, only at {', '.join(self.locations)}")
        travel = 0.0
        if frm != loc:
            if self.speed_mps is None:
                raise ValueError(f"{self.id} is stationary at `{frm}` and cannot work at `{loc}`")
            d = self.distance(frm, loc)
            if d is None:
                raise ValueError(f"{self.id} cannot find its way from `{frm}` to `{loc}`: no coordinates")
            travel = d / self.speed_mps
        return travel + self.skills[skill]

    def verdict(self, action):
        """None when the robot can do the action here, else the reason."""
        try:
            self.plan(self.location, action)
        except ValueError as e:
            return str(e)
        obj = action["inputs"].get("object")
        if obj is None and len(action["objects"]) == 1:
            obj = next(iter(action["objects"]))
        props = action["objects"].get(obj) if isinstance(obj, str) else None
        weight = props.get("weight_g") if isinstance(props, dict) else None
        if self.max_payload_g is not None and isinstance(weight, (int, float)) and weight > self.max_payload_g:
            return f"the {obj} weighs {weight:g} g; {self.id} can carry at most {self.max_payload_g:g} g"
        return None

    # queryables
    def on_check(self, msg):
        robot = self.same_robot(msg)
        reason = self.verdict(parse_action(need(msg, "action", dict), "action"))
        reply = {"robot": robot, "ok": reason is None}
        if reason is not None:
            reply["reason"] = reason
        return reply

    def on_estimate(self, msg):
        robot = self.same_robot(msg)
        actions = [parse_action(a, f"actions[{i}]") for i, a in enumerate(need(msg, "actions", list))]
        at = opt(msg, "from_location", str, self.location)
        return {"robot": robot, "seconds": self.seconds(at, actions, "actions")}

    def seconds(self, at, actions, where):
        total = 0.0
        for i, a in enumerate(actions):
            try:
                total += self.plan(at, a)
            except ValueError as e:
                raise BadRequest("invalid", str(e), f"{where}[{i}]")
            at = a["location"] if self.speed_mps is not None else at
        return total

    def on_assess(self, msg):
        """Every check and estimate of one plan in one round trip, answered in order."""
        robot = self.same_robot(msg)
        checks = []
        for i, a in enumerate(opt(msg, "checks", list, [])):
            reason = self.verdict(parse_action(a, f"checks[{i}]"))
            c = {"robot": robot, "ok": reason is None}
            if reason is not None:
                c["reason"] = reason
            checks.append(c)
        estimates = []
        for i, seg in enumerate(opt(msg, "estimates", list, [])):
            if not isinstance(seg, list):
                raise BadRequest("invalid", "expected a list of actions", f"estimates[{i}]")
            actions = [parse_action(a, f"estimates[{i}][{j}]") for j, a in enumerate(seg)]
            try:
                estimates.append({"seconds": self.seconds(self.location, actions, f"estimates[{i}]")})
            except BadRequest as e:
                estimates.append({"error": e.message})
        return {"robot": robot, "checks": checks, "estimates": estimates}

    def on_state(self, _msg):
        with self.lock:
            return self.state()

    def on_log(self, _msg):
        with self.lock:
            return {"robot": self.id, "executed": list(self.log)}

    def on_inject(self, msg):
        outcome = opt(msg, "outcome", str, "")
        count = opt(msg, "count", int, 0)
        probability = float(opt(msg, "probability", (int, float), 0.0))
        replace = opt(msg, "replace", bool, False)
        if not 0.0 <= probability <= 1.0:
            raise BadRequest("invalid", f"probability {probability} is not between 0 and 1", "probability")
        if (count > 0 or probability > 0) and not outcome.strip():
            raise BadRequest("invalid", "an injected failure needs an outcome, e.g. `navigation_error`", "outcome")
        with self.lock:
            if replace:
                self.pending_failures.clear()
                self.failure_probability = (None, 0.0)
            self.pending_failures.extend([outcome] * max(count, 0))
            if probability > 0:
                self.failure_probability = (outcome, probability)
            return {"robot": self.id, "pending_failures": len(self.pending_failures),
                    "probability": self.failure_probability[1]}

    def on_command(self, msg):
        command_id = parse_uuid(msg, "command_id")
        job_id = parse_uuid(msg, "job_id")
        node_id = need(msg, "node_id", str)
        robot = self.same_robot(msg)
        action = parse_action(need(msg, "action", dict), "action")

        def reply(duplicate, state):
            return {"command_id": command_id, "robot": robot, "duplicate": duplicate, **state}

        with self.lock:
            if command_id in self.commands:
                return reply(True, self.commands[command_id])
            if self.closing:
                return reply(False, {"state": "rejected", "reason": "the adapter is shutting down"})
            if self.current is not None:
                return reply(False, {"state": "rejected", "reason": f"busy with {self.current}"})
            reason = self.verdict(action)
            if reason is not None:
                return reply(False, {"state": "rejected", "reason": reason})
            self.current = command_id
            self.commands[command_id] = {"state": "running", "progress": 0.0}
            failure = self.pending_failures.pop(0) if self.pending_failures else None
            if failure is None and self.failure_probability[0] is not None:
                if self.rng.random() < self.failure_probability[1]:
                    failure = self.failure_probability[0]
            state = self.state()
        self.publish("state", state)
        cmd = {"command_id": command_id, "robot": robot, "job_id": job_id, "node_id": node_id}
        threading.Thread(target=self.run, args=(cmd, action, failure), daemon=True).start()
        return reply(False, {"state": "running", "progress": 0.0})

    def on_cancel(self, msg):
        """Stops the running command; its end (outcome `cancelled`) follows on outcome."""
        command_id = parse_uuid(msg, "command_id")
        robot = self.same_robot(msg)
        reason = opt(msg, "reason", str, "cancelled")
        with self.lock:
            if command_id not in self.commands:
                raise BadRequest("not_found", f"robot `{robot}` has no command {command_id}", "command_id")
            if self.current == command_id:
                self.stop[command_id] = reason
            state = self.commands[command_id]
        return {"command_id": command_id, "robot": robot, "duplicate": False, **state}

    def same_robot(self, msg):
        robot = need(msg, "robot", str)
        if robot != self.id:
            raise BadRequest("invalid", f"request names robot `{robot}` but was sent to robot `{self.id}`", "robot")
        return robot

    # execution
    def run(self, cmd, action, failure):
        self.publish("outcome", {**cmd, "state": "running", "progress": 0.0})
        seconds = self.plan(self.location, action)
        fraction = 0.5 if failure else 1.0
        real = 0.0 if self.sim_speed <= 0 or self.sim_speed == float("inf") else seconds * fraction / self.sim_speed
        steps = 10
        stopped = None
        for i in range(1, steps + 1):
            if real > 0:
                time.sleep(real / steps)
            with self.lock:
                stopped = self.stop.get(cmd["command_id"])
            if stopped is not None:
                break
            progress = fraction * i / steps
            with self.lock:
                self.commands[cmd["command_id"]] = {"state": "running", "progress": progress}
            self.publish("outcome", {**cmd, "state": "running", "progress": progress})
        if stopped is not None:
            done = {"state": "done", "outcome": "cancelled", "message": stopped}
        elif failure:
            done = {"state": "done", "outcome": failure, "message": f"injected failure after {seconds * 0.5:.1f} s"}
        else:
            done = {"state": "done", "outcome": "success", "message": None}
        with self.lock:
            self.commands[cmd["command_id"]] = done
            self.stop.pop(cmd["command_id"], None)
            self.current = None
            self.log.append(cmd["command_id"])
            if not failure and stopped is None:
                self.location = action["location"]
            state = self.state()
        # The robot is free before anyone hears it is done.
        self.publish("outcome", {**cmd, **done})
        self.publish("state", state)


# --- bus wiring ---------------------------------------------------------------------------

def serve(session, key, handler):
    """A queryable whose handler maps a request dict to a reply dict; errors become
    ErrorReply JSON and never stop the adapter."""

    def on_query(query):
        try:
            payload = query.payload.to_bytes() if query.payload is not None else b""
            reply = handler(decode(payload))
            query.reply(query.key_expr, encode(reply), encoding=JSON)
        except BadRequest as e:
            err = {"code": e.code, "message": e.message, "key": str(query.key_expr)}
            if e.field:
                err["field"] = e.field
            query.reply_err(encode(err), encoding=JSON)
        except Exception as e:  # a bug here must still answer
            query.reply_err(encode({"code": "internal", "message": repr(e), "key": str(query.key_expr)}), encoding=JSON)

    return session.declare_queryable(key, on_query)


def skill_arg(text):
    name, _, seconds = text.partition("=")
    if not name or not seconds:
        raise argparse.ArgumentTypeError(f"`{text}`: expected SKILL=SECONDS, e.g. store=5")
    return name, float(seconds)


def map_arg(text):
    name, _, xy = text.partition("=")
    try:
        x, y = (float(c) for c in xy.split(","))
    except ValueError:
        raise argparse.ArgumentTypeError(f"`{text}`: expected LOCATION=X,Y, e.g. storage=0,0")
    return name, (x, y)


def main(argv=None):
    p = argparse.ArgumentParser(description="A simulated skillmesh robot adapter in Python.")
    p.add_argument("--connect", default="tcp/127.0.0.1:7447", help="router endpoint")
    p.add_argument("--robot-id", default="conveyor_1")
    p.add_argument("--robot-type", default="Conveyor")
    p.add_argument("--instance", default=uuid.uuid4().hex[:8], help="names the adapter token")
    p.add_argument("--location", default="shipping", help="where the robot is")
    p.add_argument("--skill", action="append", type=skill_arg, metavar="SKILL=SECONDS",
                   help="a skill and its duration (repeatable; default store=5)")
    p.add_argument("--locations", type=lambda s: [l for l in s.split(",") if l],
                   help="comma-separated locations the skills may be used at (default: --location)")
    p.add_argument("--max-payload-g", type=float, help="heaviest object (weight_g) it takes")
    p.add_argument("--speed-mps", type=float, help="makes the robot mobile (needs --map)")
    p.add_argument("--map", action="append", type=map_arg, metavar="LOCATION=X,Y")
    p.add_argument("--sim-speed", type=float, default=1.0, help="time runs this many times faster; 0 = no waiting")
    p.add_argument("--seed", type=int, default=0, help="seed of probabilistic failure injection")
    p.add_argument("--no-assess", action="store_true",
                   help="serve only the per-question check/estimate keys, like an adapter "
                        "written before `assess` (the planner falls back to them)")
    p.add_argument("--exit-on-stdin-eof", action="store_true",
                   help="shut down gracefully when stdin closes (for supervisors and tests)")
    args = p.parse_args(argv)

    conf = zenoh.Config()
    conf.insert_json5("mode", '"client"')
    conf.insert_json5("connect/endpoints", json.dumps([args.connect]))
    conf.insert_json5("scouting/multicast/enabled", "false")
    session = zenoh.open(conf)
    rid = args.robot_id
    base = f"skillmesh/robot/{rid}"

    def publish(what, msg):
        session.put(f"{base}/{what}", encode(msg), encoding=JSON)

    robot = Robot(args, publish)
    queryables = [serve(session, f"{base}/{name}", getattr(robot, f"on_{name}"))
                  for name in ("check", "estimate", "assess", "command", "cancel", "state", "inject", "log")
                  if not (args.no_assess and name == "assess")]
    # Queryables first, then the token: a robot seen alive answers at once.
    tokens = [session.liveliness().declare_token(f"{base}/alive"),
              session.liveliness().declare_token(f"skillmesh/adapter/{args.robot_type}/{args.instance}")]
    publish("state", robot.state())
    print(f"adapter.py: serving {rid} ({args.robot_type}) via {args.connect}", flush=True)

    stop = threading.Event()
    for sig in (signal.SIGINT, signal.SIGTERM):
        signal.signal(sig, lambda *_: stop.set())
    if args.exit_on_stdin_eof:
        def watch_stdin():
            while sys.stdin.buffer.read(4096):
                pass
            stop.set()
        threading.Thread(target=watch_stdin, daemon=True).start()
    stop.wait()

    # Graceful shutdown: refuse new commands, let a running one finish (up to 5 s).
    with robot.lock:
        robot.closing = True
    deadline = time.time() + 5
    while robot.current is not None and time.time() < deadline:
        time.sleep(0.05)
    for t in tokens:
        t.undeclare()
    for q in queryables:
        q.undeclare()
    session.close()
    return 0


if __name__ == "__main__":
    sys.exit(main())
