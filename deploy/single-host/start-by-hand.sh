#!/usr/bin/env bash
# The processes of `skillmesh up`, started by hand on one host: a router process instead
# of the launcher's embedded one, then each service as a client of it. Ctrl-C stops all.
#
# Usage (from the repository root, after `cargo build -p skillmesh-cli`):
#   deploy/single-host/start-by-hand.sh [ENDPOINT] [STATE_DIR]
#   SKILLMESH=target/debug/skillmesh SIM_SPEED=10 deploy/single-host/start-by-hand.sh
set -euo pipefail

EP=${1:-tcp/127.0.0.1:7447}
STATE=${2:-state-by-hand}
BIN=${SKILLMESH:-target/debug/skillmesh}
KB=${KB:-kb/mrk40}
TASKS=${TASKS:-tasks/mrk40}
SIM_SPEED=${SIM_SPEED:-1}
TYPES=${TYPES:-"MobiPick YuMi Mavic2 Sawyer KukaArm MiRToolbox BaxterMobile"}

mkdir -p "$STATE/logs"
pids=()
stop() {
  for p in "${pids[@]}"; do kill -TERM "$p" 2>/dev/null || true; done
  wait
}
trap stop EXIT INT TERM

start() { # NAME ARGS...
  local name=$1; shift
  SKILLMESH_INSTANCE=$name "$BIN" "$@" >>"$STATE/logs/$name.log" 2>&1 &
  pids+=($!)
}

start router   router --listen "$EP"
start kb       service kb --kb "$KB" --state-dir "$STATE/kb" --connect "$EP"
start nlu      service nlu --tasks "$TASKS" --connect "$EP"
start dialogue service dialogue --tasks "$TASKS" --connect "$EP"
start planner  service planner --tasks "$TASKS" --connect "$EP"
start executor service executor --state-dir "$STATE/executor" --connect "$EP"
for t in $TYPES; do
  start "sim-$t" service sim-robot --type "$t" --sim-speed "$SIM_SPEED" --connect "$EP"
done
echo "skillmesh started by hand on $EP (logs in $STATE/logs); try: $BIN robots --connect $EP"
wait
