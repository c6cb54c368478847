#!/usr/bin/env bash
# Installs what the skillmesh-dashboard-service tests need on a fresh Debian machine, and
# nothing when it is all there: Debian's `chromium` (the real browser the tests drive,
# headless) and `chromium-driver` (its WebDriver server, `chromedriver`).
# Called from .ci/run; afterwards
# `SKILLMESH_DASHBOARD_REQUIRE=1 cargo test -p skillmesh-dashboard-service`.
set -euo pipefail

have() {
  { command -v chromium >/dev/null 2>&1 || command -v chromium-browser >/dev/null 2>&1; } \
    && command -v chromedriver >/dev/null 2>&1
}
if ! have; then
  export DEBIAN_FRONTEND=noninteractive
  apt-get update -qq
  apt-get install -y -qq --no-install-recommends chromium chromium-driver >/dev/null
fi
have || { echo "dashboard-deps: chromium / chromedriver did not install"; exit 1; }
echo "dashboard-deps: $(chromium --version 2>/dev/null || chromium-browser --version), $(chromedriver --version | cut -d' ' -f1-2) ready"
