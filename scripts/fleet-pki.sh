#!/usr/bin/env bash
# The fleet's DDS Security material, made with openssl (OMG DDS Security 1.1, Cyclone DDS's
# built-in plugins from Debian's libddsc0debian):
#
#   scripts/fleet-pki.sh OUT_DIR [--nodes master,uav1,uav2,uav3,sim,operator] [--domains 0-230]
#                                [--days 365] [--not-after 2030-01-01T00:00:00]
#
# OUT_DIR/ca/           the identity CA and the permissions CA (keys and self-signed certificates)
# OUT_DIR/governance.p7s  unauthenticated participants refused; discovery and liveliness
#                       encrypted; every topic's data encrypted, its submessages signed; read and
#                       write access checked against each node's permissions
# OUT_DIR/<node>/       key.pem, cert.pem (CN=<node>), permissions.xml and .p7s (its role's
#                       topics, signed by the permissions CA), security.xml (the Cyclone fragment
#                       `--secure OUT_DIR` loads for that node)
#
# Roles, by node name: `master` publishes assignments and its heartbeat; `uavN` its vehicle's
# state, status, estimates, heartbeat and set-points, and reads only its own feed and images;
# `sim` the clock, feeds and images; `operator` orders to the master. Every node reads the fleet's
# common topics. PX4's DDS topics (rt/[px4_N/]fmu/...) are allowed to the vehicles and the simulator.
#
# Adding a vehicle: run the script again with the new list into a new folder, or sign one more
# node with the same CAs (ADD=1 keeps OUT_DIR/ca and makes the nodes that are missing).
# Revoking one: remove its folder and re-sign the others' permissions with a shorter validity;
# a node whose permissions expired is refused at start and by every peer in the handshake.
set -euo pipefail

usage() { echo "usage: $0 OUT_DIR [--nodes a,b,...] [--domains MIN-MAX] [--days N] [--not-after ISO8601]" >&2; exit 2; }
[ $# -ge 1 ] || usage
OUT=$1
shift
NODES=master,uav1,uav2,uav3,sim,operator
DOMAINS=0-230
DAYS=365
NOT_AFTER=""
while [ $# -gt 0 ]; do
  case $1 in
    --nodes) NODES=$2; shift 2 ;;
    --domains) DOMAINS=$2; shift 2 ;;
    --days) DAYS=$2; shift 2 ;;
    --not-after) NOT_AFTER=$2; shift 2 ;;
    *) usage ;;
  esac
done
DMIN=${DOMAINS%-*}
DMAX=${DOMAINS#*-}
[ -n "$NOT_AFTER" ] || NOT_AFTER=$(date -u -d "+$DAYS days" +%Y-%m-%dT%H:%M:%S)
NOT_BEFORE=$(date -u -d "-1 day" +%Y-%m-%dT%H:%M:%S)

# The plugins Debian ships outside the loader's path.
PLUGINS=$(dpkg -L libddsc0debian 2>/dev/null | grep -m1 'libdds_security_auth.so$' | xargs -r dirname || true)
[ -n "$PLUGINS" ] || { echo "fleet-pki: Cyclone's security plugins not found (apt-get install libddsc0debian)" >&2; exit 1; }

mkdir -p "$OUT/ca"
OUT=$(cd "$OUT" && pwd)
CA=$OUT/ca
subject() { echo "/O=interceptor fleet/CN=$1"; }

# The two CAs (ECDSA P-256: Cyclone's plugins take it, and it is quick to make).
for ca in identity permissions; do
  [ -f "$CA/$ca.key.pem" ] && [ -n "${ADD:-}" ] && continue
  openssl ecparam -name prime256v1 -genkey -noout -out "$CA/$ca.key.pem"
  openssl req -x509 -new -key "$CA/$ca.key.pem" -out "$CA/$ca.cert.pem" -days "$DAYS" \
    -subj "$(subject "interceptor $ca CA")" 2> /dev/null
done

sign() { openssl smime -sign -in "$1" -text -out "$2" -signer "$CA/permissions.cert.pem" -inkey "$CA/permissions.key.pem"; }

cat > "$OUT/governance.xml" <<EOF
<?xml version="1.0" encoding="utf-8"?>
<dds xmlns:xsi="http://www.w3.org/2001/XMLSchema-instance"
     xsi:noNamespaceSchemaLocation="http://www.omg.org/spec/DDS-SECURITY/20170901/omg_shared_ca_governance.xsd">
  <domain_access_rules>
    <domain_rule>
      <domains><id_range><min>$DMIN</min><max>$DMAX</max></id_range></domains>
      <allow_unauthenticated_participants>false</allow_unauthenticated_participants>
      <enable_join_access_control>true</enable_join_access_control>
      <discovery_protection_kind>ENCRYPT</discovery_protection_kind>
      <liveliness_protection_kind>ENCRYPT</liveliness_protection_kind>
      <rtps_protection_kind>NONE</rtps_protection_kind>
      <topic_access_rules>
        <topic_rule>
          <topic_expression>*</topic_expression>
          <enable_discovery_protection>true</enable_discovery_protection>
          <enable_liveliness_protection>true</enable_liveliness_protection>
          <enable_read_access_control>true</enable_read_access_control>
          <enable_write_access_control>true</enable_write_access_control>
          <metadata_protection_kind>SIGN</metadata_protection_kind>
          <data_protection_kind>ENCRYPT</data_protection_kind>
        </topic_rule>
      </topic_access_rules>
    </domain_rule>
  </domain_access_rules>
</dds>
EOF
sign "$OUT/governance.xml" "$OUT/governance.p7s"

# The topics a node of each role publishes and subscribes to, as <topic> lines. The fleet's shared
# topics (states, heartbeats, statuses, estimates, set-points, assignments) are written in the
# writer's own partition, its node's name, and no other (PUB_OWN), so that which vehicle a sample
# speaks for is its writer's identity (comms/dds_bus.h); they are read in any (SUB_ANY). The rest
# is in the default partition.
topics() { for t in "$@"; do echo "            <topic>$t</topic>"; done; }
role_topics() {  # node -> PUB_OWN, PUB, SUB_ANY, SUB
  local node=$1
  PUB_OWN=() PUB=() SUB_ANY=('rt/interceptor/*') SUB=()
  case $node in
    master) PUB_OWN=(rt/interceptor/task_assignment rt/interceptor/heartbeat)
            SUB=('rt/interceptor/*') ;;
    sim) PUB=(rt/interceptor/sim/clock 'rt/*/sim/feed' 'rt/*/sim/image' 'rt/*fmu/out/*')
         SUB=('rt/interceptor/*' 'rt/*fmu/in/*') ;;
    operator) PUB=(rt/interceptor/operator/order)
              SUB_ANY=() ;;
    *) PUB_OWN=(rt/interceptor/uav_state rt/interceptor/heartbeat rt/interceptor/task_status
                rt/interceptor/target_estimate rt/interceptor/sim/setpoint)
       PUB=('rt/*fmu/in/*')
       SUB=('rt/interceptor/*' "rt/$node/sim/*" 'rt/*fmu/out/*') ;;
  esac
}

# One <publish> or <subscribe> rule: its kind, the partition (none: the default one), the topics.
rule() {
  local kind=$1 partition=$2
  shift 2
  [ $# -gt 0 ] || return 0
  echo "        <$kind>"
  echo '          <topics>'
  topics "$@"
  echo '          </topics>'
  [ -n "$partition" ] && echo "          <partitions><partition>$partition</partition></partitions>"
  echo "        </$kind>"
}

IFS=, read -r -a NODE_LIST <<< "$NODES"
for node in "${NODE_LIST[@]}"; do
  dir=$OUT/$node
  [ -f "$dir/cert.pem" ] && [ -n "${ADD:-}" ] && continue
  mkdir -p "$dir"
  openssl ecparam -name prime256v1 -genkey -noout -out "$dir/key.pem"
  openssl req -new -key "$dir/key.pem" -out "$dir/cert.csr" -subj "$(subject "$node")" 2> /dev/null
  openssl x509 -req -in "$dir/cert.csr" -CA "$CA/identity.cert.pem" -CAkey "$CA/identity.key.pem" \
    -CAcreateserial -days "$DAYS" -out "$dir/cert.pem" 2> /dev/null
  rm -f "$dir/cert.csr"
  chmod 600 "$dir/key.pem"
  name=$(openssl x509 -noout -subject -nameopt RFC2253 -in "$dir/cert.pem" | sed 's/^subject=//')
  role_topics "$node"
  {
    echo '<?xml version="1.0" encoding="utf-8"?>'
    echo '<dds xmlns:xsi="http://www.w3.org/2001/XMLSchema-instance"'
    echo '     xsi:noNamespaceSchemaLocation="http://www.omg.org/spec/DDS-SECURITY/20170901/omg_shared_ca_permissions.xsd">'
    echo '  <permissions>'
    echo "    <grant name=\"$node\">"
    echo "      <subject_name>$name</subject_name>"
    echo "      <validity><not_before>$NOT_BEFORE</not_before><not_after>$NOT_AFTER</not_after></validity>"
    echo '      <allow_rule>'
    echo "        <domains><id_range><min>$DMIN</min><max>$DMAX</max></id_range></domains>"
    rule publish "$node" "${PUB_OWN[@]}"
    rule publish "" "${PUB[@]}"
    rule subscribe '*' "${SUB_ANY[@]}"
    rule subscribe "" "${SUB[@]}"
    echo '      </allow_rule>'
    echo '      <default>DENY</default>'
    echo '    </grant>'
    echo '  </permissions>'
    echo '</dds>'
  } > "$dir/permissions.xml"
  sign "$dir/permissions.xml" "$dir/permissions.p7s"
  cat > "$dir/security.xml" <<EOF
<CycloneDDS xmlns="https://cdds.io/config">
  <Domain Id="any">
    <Security>
      <Authentication>
        <Library path="$PLUGINS/libdds_security_auth.so" initFunction="init_authentication" finalizeFunction="finalize_authentication"/>
        <IdentityCA>file:$CA/identity.cert.pem</IdentityCA>
        <IdentityCertificate>file:$dir/cert.pem</IdentityCertificate>
        <PrivateKey>file:$dir/key.pem</PrivateKey>
      </Authentication>
      <Cryptographic>
        <Library path="$PLUGINS/libdds_security_crypto.so" initFunction="init_crypto" finalizeFunction="finalize_crypto"/>
      </Cryptographic>
      <AccessControl>
        <Library path="$PLUGINS/libdds_security_ac.so" initFunction="init_access_control" finalizeFunction="finalize_access_control"/>
        <PermissionsCA>file:$CA/permissions.cert.pem</PermissionsCA>
        <Governance>file:$OUT/governance.p7s</Governance>
        <Permissions>file:$dir/permissions.p7s</Permissions>
      </AccessControl>
    </Security>
  </Domain>
</CycloneDDS>
EOF
done
echo "fleet-pki: $OUT (nodes $NODES, domains $DMIN-$DMAX, permissions until $NOT_AFTER)"
