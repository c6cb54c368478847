// A third-party virtual AGV for the skillmesh-vda5050 tests: vda-5050-lib@1.4.0's
// AgvController + VirtualAgvAdapter, configured from one JSON argument. Prints one JSON
// line per event on stdout: `started`, every `order` and `instantActions` it receives,
// and with `printStateMs` its own state.
"use strict";
const { AgvController, VirtualAgvAdapter } = require("vda-5050-lib");

const cfg = JSON.parse(process.argv[2] || "{}");
const out = (o) => process.stdout.write(JSON.stringify(o) + "\n");

async function main() {
  const agvId = { manufacturer: cfg.manufacturer, serialNumber: cfg.serialNumber };
  const clientOptions = {
    interfaceName: cfg.interfaceName || "uagv",
    vdaVersion: "2.0.0",
    transport: {
      brokerUrl: cfg.brokerUrl,
      heartbeat: cfg.keepAliveS || 1,
      reconnectPeriod: cfg.reconnectMs || 200,
      connectTimeout: 5000,
    },
  };
  const controllerOptions = {
    agvAdapterType: VirtualAgvAdapter,
    publishStateInterval: cfg.publishStateIntervalMs || 1000,
    publishVisualizationInterval: 0,
  };
  const adapterOptions = {
    initialPosition: cfg.initialPosition,
    vehicleSpeed: cfg.vehicleSpeed || 2,
    timeLapse: cfg.timeLapse || 1,
    // More VirtualAgvAdapterOptions (batteryMaxReach, lowBatteryChargeThreshold, ...).
    ...(cfg.adapter || {}),
  };
  const agv = new AgvController(agvId, clientOptions, controllerOptions, adapterOptions);
  await agv.start();
  // The library's virtual AGV reports an empty factsheet (set when it attaches, at
  // start); a test may give it a real one, published on the instant action factsheetRequest.
  if (cfg.factsheet) agv.updateFactsheet(cfg.factsheet);
  await agv.subscribe("order", (o) =>
    out({ event: "order", orderId: o.orderId, orderUpdateId: o.orderUpdateId, nodes: o.nodes.map((n) => n.nodeId) }));
  await agv.subscribe("instantActions", (ia) =>
    out({ event: "instantActions", actions: (ia.instantActions || ia.actions || []).map((a) => a.actionType) }));
  // `printStateMs`: the vehicle's own view every so often (`state` lines), so a test can
  // see it stop after cancelOrder or drive on after a broker restart.
  if (cfg.printStateMs) {
    setInterval(() => {
      const s = agv.currentState || {};
      const p = s.agvPosition || {};
      out({
        event: "state", orderId: s.orderId, lastNodeId: s.lastNodeId, driving: s.driving,
        x: p.x, y: p.y, nodeStates: (s.nodeStates || []).length, edgeStates: (s.edgeStates || []).length,
        battery: s.batteryState && s.batteryState.batteryCharge,
      });
    }, cfg.printStateMs);
  }
  out({ event: "started" });
  const stop = async () => {
    try { await agv.stop(); } catch (e) { /* already gone */ }
    process.exit(0);
  };
  process.on("SIGTERM", stop);
  process.on("SIGINT", stop);
}

main().catch((e) => {
  process.stderr.write(`virtual AGV failed: ${e && e.stack || e}\n`);
  process.exit(1);
});
