#!/usr/bin/env bash
# Copies deploy/secure/ to OUT_DIR (default /etc/skillmesh/secure) with a fresh random
# password per user: users.txt (the routers' dictionary), each client config and each
# router's own login (router-a in router.json5, router-b in router-host-b.json5) agree.
#
# Usage: deploy/secure/make-users.sh [OUT_DIR]
#   then point dictionary_file in the router configs at OUT_DIR/users.txt (the default
#   /etc/skillmesh/secure/users.txt already is) and copy each host's files there.
set -euo pipefail

SRC=$(cd "$(dirname "$0")" && pwd)
OUT=${1:-/etc/skillmesh/secure}
mkdir -p "$OUT/clients"
umask 077
cp "$SRC"/router.json5 "$SRC"/router-host-b.json5 "$OUT/"
cp "$SRC"/clients/*.json5 "$OUT/clients/"
: > "$OUT/users.txt"
while IFS=: read -r user _; do
  [[ -z $user ]] && continue
  pw=$(openssl rand -hex 16)
  echo "$user:$pw" >> "$OUT/users.txt"
  files=()
  case $user in
    router-a) files=("$OUT/router.json5") ;;
    router-b) files=("$OUT/router-host-b.json5") ;;
    *) [[ -f $OUT/clients/$user.json5 ]] && files=("$OUT/clients/$user.json5") ;;
  esac
  for f in "${files[@]}"; do
    sed -i "s/password: \"change-me-$user\"/password: \"$pw\"/" "$f"
  done
done < "$SRC/users.txt"
chmod 0600 "$OUT"/users.txt "$OUT"/*.json5 "$OUT"/clients/*.json5
if grep -rl 'change-me-' "$OUT" >/dev/null; then
  echo "warning: example passwords left in: $(grep -rl 'change-me-' "$OUT" | tr '\n' ' ')" >&2
fi
echo "users and configs with fresh passwords in $OUT"
