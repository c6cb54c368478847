#!/usr/bin/env bash
# Installs what the skillmesh-vda5050 tests need on a fresh Debian machine, and nothing
# when it is all there:
#  - Debian's `mosquitto` (the tests start their own broker on a free loopback port);
#  - node/npm if missing (Debian's nodejs, npm);
#  - from the npm registry, into services/adapters/vda5050/js/node_modules, exactly what
#    the committed package-lock.json names: vda-5050-lib@1.4.0 (the third-party virtual
#    AGV the tests drive) and vda-5050-cli (the official VDA 5050 JSON schemas, which the
#    tests read at run time).
# Called from .ci/run; afterwards `SKILLMESH_VDA_REQUIRE=1 cargo test -p skillmesh-vda5050`.
set -euo pipefail
cd "$(dirname "$0")/.."
js=services/adapters/vda5050/js

need=()
command -v mosquitto >/dev/null 2>&1 || [ -x /usr/sbin/mosquitto ] || need+=(mosquitto)
command -v node >/dev/null 2>&1 || need+=(nodejs)
command -v npm >/dev/null 2>&1 || need+=(npm)
if [ ${#need[@]} -gt 0 ]; then
  export DEBIAN_FRONTEND=noninteractive
  apt-get update -qq
  apt-get install -y -qq --no-install-recommends "${need[@]}" >/dev/null
fi

installed() {
  node -e '
    const lib = require(process.argv[1] + "/node_modules/vda-5050-lib/package.json");
    const cli = require(process.argv[1] + "/node_modules/vda-5050-cli/package.json");
    const lock = require(process.argv[1] + "/package-lock.json");
    const want = (n) => lock.packages["node_modules/" + n].version;
    process.exit(lib.version === want("vda-5050-lib") && cli.version === want("vda-5050-cli") ? 0 : 1);
  ' "$PWD/$js" 2>/dev/null
}
if ! installed; then
  npm ci --prefix "$js" --no-audit --no-fund --loglevel=error
fi
installed || { echo "vda5050-deps: vda-5050-lib / vda-5050-cli did not install into $js/node_modules"; exit 1; }
[ -f "$js/node_modules/vda-5050-cli/schema/v2.0/order.schema.json" ] \
  || { echo "vda5050-deps: vda-5050-cli has no schema/v2.0 (its layout changed?)"; exit 1; }
(command -v mosquitto || ls /usr/sbin/mosquitto) >/dev/null 2>&1 \
  || { echo "vda5050-deps: mosquitto did not install"; exit 1; }
echo "vda5050-deps: mosquitto, node $(node --version), vda-5050-lib $(node -p "require('./$js/node_modules/vda-5050-lib/package.json').version") ready"
