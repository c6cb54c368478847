#!/usr/bin/env bash
# Makes the certificates of the TLS variant (deploy/tls/) with openssl:
#   ca.pem / ca-key.pem            the site's certificate authority (keep ca-key.pem offline)
#   router-a.pem / router-a-key.pem  host A's router: server name(s) + client (for other routers)
#   router-b.pem / router-b-key.pem  host B's router
#   <name>.pem / <name>-key.pem    one client certificate per service and person; the
#                                  certificate's common name (CN) is what the ACL matches.
#
# Usage: deploy/tls/make-certs.sh [OUT_DIR] (default /etc/skillmesh/tls)
#   HOST_A=host-a.factory HOST_B=host-b.factory DAYS=825 deploy/tls/make-certs.sh ./certs
# Re-running keeps an existing CA and re-issues the other certificates.
set -euo pipefail

OUT=${1:-/etc/skillmesh/tls}
HOST_A=${HOST_A:-host-a.factory}
HOST_B=${HOST_B:-host-b.factory}
DAYS=${DAYS:-825}
CLIENTS=${CLIENTS:-"kb nlu dialogue planner executor adapter worker operator"}

mkdir -p "$OUT"
cd "$OUT"
umask 077

if [[ ! -f ca.pem ]]; then
  openssl req -x509 -newkey rsa:3072 -nodes -sha256 -days 3650 \
    -keyout ca-key.pem -out ca.pem -subj "/O=skillmesh/CN=skillmesh site CA" \
    -addext "basicConstraints=critical,CA:TRUE" \
    -addext "keyUsage=critical,keyCertSign,cRLSign"
fi

# issue NAME SUBJECT_ALT_NAMES EXTENDED_KEY_USAGE
issue() {
  local name=$1 san=$2 eku=$3
  openssl req -newkey rsa:2048 -nodes -sha256 \
    -keyout "$name-key.pem" -out "$name.csr" -subj "/O=skillmesh/CN=$name"
  {
    echo "basicConstraints=critical,CA:FALSE"
    echo "keyUsage=critical,digitalSignature,keyEncipherment"
    echo "extendedKeyUsage=$eku"
    [[ -n $san ]] && echo "subjectAltName=$san"
  } > "$name.ext"
  openssl x509 -req -in "$name.csr" -CA ca.pem -CAkey ca-key.pem -CAcreateserial \
    -days "$DAYS" -sha256 -extfile "$name.ext" -out "$name.pem"
  rm -f "$name.csr" "$name.ext"
}

# Routers: the names clients and other routers dial (verify_name_on_connect), plus
# loopback for the services on the same host; clientAuth for router-to-router links.
issue router-a "DNS:$HOST_A,DNS:localhost,IP:127.0.0.1" "serverAuth,clientAuth"
issue router-b "DNS:$HOST_B,DNS:localhost,IP:127.0.0.1" "serverAuth,clientAuth"
for c in $CLIENTS; do
  issue "$c" "" "clientAuth"
done
rm -f ca.srl
chmod 0644 ./*.pem
chmod 0600 ./*-key.pem
for c in router-a router-b $CLIENTS; do
  openssl verify -CAfile ca.pem "$c.pem" >/dev/null
done
echo "certificates in $OUT: ca.pem, router-a, router-b, $CLIENTS"
