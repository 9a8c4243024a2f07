#!/usr/bin/env bash
# Makes a lab's DDS Security material (docs/deploy.md, "Security"):
#
#   make-lab-ca.sh OUT_DIR [--days N] [--roles r1,r2,...] [--force]
#
#   OUT_DIR/ca.key, ca.pem            the lab CA (EC P-256, self-signed); it is both the
#                                     identity CA and the permissions CA
#   OUT_DIR/<role>.key, <role>.pem    each role's identity (EC P-256, subject
#                                     "CN=pilcfd-<role>,O=pilcfd-lab"), signed by the CA
#   OUT_DIR/governance.xml, .p7s      the domain's protection kinds, signed (S/MIME)
#   OUT_DIR/permissions-<role>.xml, .p7s   the role's grant, signed (S/MIME)
#   OUT_DIR/security-<role>.xml       the <Security> element of Cyclone's configuration for
#                                     the role (security-fragment.sh), for
#                                     PILCFD_LAB_SECURITY_XML or a host's own config
#   OUT_DIR/cyclonedds-security-<role>.xml  the same element as a configuration that follows
#                                     a host's own in CYCLONEDDS_URI (pilcfd run --hosts)
#   OUT_DIR/validity.txt              the validity window every certificate and grant states
#
# Roles: sim, cockpit, bridge, monitor, operator (the default: all of them). The topics each
# role may publish and subscribe are listed in grants_of below, taken from the programs.
# --days N: validity of the CA, the identities and the grants from now (default 365, 1..3650).
# Refuses to write into an OUT_DIR that already holds a CA unless --force is given (which
# replaces everything, CA included: every host then needs the new files).
#
# Cyclone DDS 0.10.2 (Debian 12) accepts identity keys of RSA-2048 or EC P-256 only (RSA-3072,
# P-384 and Ed25519 are refused as an unknown algorithm), and reads governance and permissions
# signed as S/MIME with `openssl smime -sign -text`. Needs openssl.
set -euo pipefail

HERE="$(cd "$(dirname "$0")" && pwd)"
ALL_ROLES=(sim cockpit bridge monitor operator)

die() { echo "make-lab-ca.sh: $*" >&2; exit 2; }

out=""
days=365
roles_csv=""
force=0
while [[ $# -gt 0 ]]; do
    case "$1" in
        --days) [[ $# -ge 2 ]] || die "--days needs a value (1..3650)"; days="$2"; shift 2 ;;
        --roles) [[ $# -ge 2 ]] || die "--roles needs a comma-separated list (of: ${ALL_ROLES[*]})"; roles_csv="$2"; shift 2 ;;
        --force) force=1; shift ;;
        -h|--help) sed -n '2,27p' "$0"; exit 0 ;;
        -*) die "unknown option '$1' (options: --days N, --roles r1,r2, --force)" ;;
        *) [[ -z "$out" ]] || die "one OUT_DIR only (got '$out' and '$1')"; out="$1"; shift ;;
    esac
done
[[ -n "$out" ]] || die "usage: make-lab-ca.sh OUT_DIR [--days N] [--roles r1,r2,...] [--force]"
if ! [[ "$days" =~ ^[0-9]+$ ]] || (( days < 1 || days > 3650 )); then
    die "--days '$days': a whole number of days in [1, 3650]"
fi
command -v openssl >/dev/null || die "openssl not found (deploy/install-deps.sh installs it)"

roles=()
if [[ -z "$roles_csv" ]]; then
    roles=("${ALL_ROLES[@]}")
else
    IFS=',' read -r -a roles <<< "$roles_csv"
    for r in "${roles[@]}"; do
        [[ " ${ALL_ROLES[*]} " == *" $r "* ]] || die "--roles: unknown role '$r' (roles: ${ALL_ROLES[*]})"
    done
fi

if [[ -e "$out/ca.pem" && $force -eq 0 ]]; then
    die "$out already holds a lab CA (ca.pem); refusing to overwrite it (pass --force to replace everything)"
fi

# The topics of each role, "publish" and "subscribe", from the programs' readers and writers
# (sim_server/app, cockpit_bridge/app, cfd_cluster/bridge, monitor/app): the sim also writes
# SimCommand (its CMD_STOP ends the CFD job and the monitor); every program but the monitor
# publishes Telemetry. The operator is whoever commands a run (pause, run, stop).
# The sim also writes AircraftStateInterop (pilcfd-sim --interop-rate-hz), the mirror for
# other vendors' readers: no role reads it (a foreign reader has no identity of this CA, so
# it cannot join a secured domain: docs/deploy.md, "Security"). The clock probes: the monitor
# writes ClockProbe, the sim, the bridge and the cockpit answer with ClockReply.
grants_of() {
    case "$1" in
        sim)      pub="pilcfd_AircraftState pilcfd_RotorSources pilcfd_SimCommand pilcfd_Telemetry pilcfd_AircraftStateInterop pilcfd_ClockReply"
                  sub="pilcfd_PilotInput pilcfd_FlowSamples pilcfd_SimCommand pilcfd_ClockProbe" ;;
        cockpit)  pub="pilcfd_PilotInput pilcfd_Telemetry pilcfd_ClockReply"
                  sub="pilcfd_AircraftState pilcfd_ClockProbe" ;;
        bridge)   pub="pilcfd_FlowSamples pilcfd_Telemetry pilcfd_ClockReply"
                  sub="pilcfd_RotorSources pilcfd_SimCommand pilcfd_ClockProbe" ;;
        monitor)  pub="pilcfd_ClockProbe"
                  sub="pilcfd_PilotInput pilcfd_AircraftState pilcfd_RotorSources pilcfd_FlowSamples pilcfd_Telemetry pilcfd_SimCommand pilcfd_ClockReply" ;;
        operator) pub="pilcfd_SimCommand"
                  sub="pilcfd_Telemetry" ;;
    esac
}

# Written into a temporary folder and moved into place at the end: a failure leaves OUT_DIR
# as it was.
mkdir -p "$out"
out="$(cd "$out" && pwd)"
tmp="$(mktemp -d "$out/.make-lab-ca.XXXXXX")"
trap 'rm -rf "$tmp"' EXIT

# The validity window: from a minute ago (Cyclone refuses a grant whose not_before is not
# strictly in the past) to now + N days; certificates and grants state the same one.
start_epoch=$(( $(date -u +%s) - 60 ))
end_epoch=$(( start_epoch + days * 86400 ))
not_before_xml="$(date -u -d "@$start_epoch" +%Y-%m-%dT%H:%M:%S)"
not_after_xml="$(date -u -d "@$end_epoch" +%Y-%m-%dT%H:%M:%S)"
not_before_asn1="$(date -u -d "@$start_epoch" +%Y%m%d%H%M%SZ)"
not_after_asn1="$(date -u -d "@$end_epoch" +%Y%m%d%H%M%SZ)"

quiet() { "$@" >/dev/null 2>"$tmp/openssl.err" || { cat "$tmp/openssl.err" >&2; die "openssl failed: $*"; }; }

# The CA.
cat > "$tmp/ca.cnf" <<EOF
[req]
distinguished_name = dn
prompt = no
x509_extensions = ca_ext
[dn]
O = pilcfd-lab
CN = pilcfd-lab-ca
[ca_ext]
basicConstraints = critical, CA:TRUE
keyUsage = critical, keyCertSign, cRLSign, digitalSignature
subjectKeyIdentifier = hash
[id_ext]
basicConstraints = critical, CA:FALSE
keyUsage = critical, digitalSignature, keyAgreement
authorityKeyIdentifier = keyid
[ca]
default_ca = lab
[lab]
database = $tmp/index.txt
new_certs_dir = $tmp/newcerts
serial = $tmp/serial
default_md = sha256
policy = any
unique_subject = no
copy_extensions = none
[any]
O = supplied
CN = supplied
EOF
touch "$tmp/index.txt"
mkdir -p "$tmp/newcerts"
openssl rand -hex 8 > "$tmp/serial"

quiet openssl genpkey -algorithm EC -pkeyopt ec_paramgen_curve:P-256 -out "$tmp/ca.key"
quiet openssl req -new -key "$tmp/ca.key" -config "$tmp/ca.cnf" -out "$tmp/ca.csr"
quiet openssl ca -batch -selfsign -config "$tmp/ca.cnf" -keyfile "$tmp/ca.key" -in "$tmp/ca.csr" \
    -extensions ca_ext -startdate "$not_before_asn1" -enddate "$not_after_asn1" -notext -out "$tmp/ca.pem"

# The identities.
for r in "${roles[@]}"; do
    quiet openssl genpkey -algorithm EC -pkeyopt ec_paramgen_curve:P-256 -out "$tmp/$r.key"
    quiet openssl req -new -key "$tmp/$r.key" -subj "/O=pilcfd-lab/CN=pilcfd-$r" -out "$tmp/$r.csr"
    quiet openssl ca -batch -config "$tmp/ca.cnf" -cert "$tmp/ca.pem" -keyfile "$tmp/ca.key" -in "$tmp/$r.csr" \
        -extensions id_ext -startdate "$not_before_asn1" -enddate "$not_after_asn1" -notext -out "$tmp/$r.pem"
done

# Governance: one rule for every domain (0..230, PILCFD_DDS_DOMAIN's range).
#   allow_unauthenticated_participants false, enable_join_access_control true: a participant
#     without an identity of this CA and a grant of it cannot join, so it neither sees nor
#     sends anything on the lab's topics.
#   discovery ENCRYPT: the secure discovery topics carry which topics and types each
#     participant uses; outsiders learn nothing from them.
#   liveliness SIGN: liveliness messages carry nothing secret; signing keeps them from being forged.
#   rtps NONE: the per-topic protection below already authenticates every user submessage;
#     protecting whole RTPS messages on top would cost a second MAC over the 242 kB FlowSamples.
#   Per topic, read and write access control on for every pilcfd topic (the grants decide);
#     metadata SIGN for every topic (each submessage is authenticated: no injection, no
#     replay of a changed header); data ENCRYPT for the small topics that carry what the pilot
#     does, what the aircraft does and the commands (PilotInput, AircraftState, SimCommand,
#     Telemetry); data NONE for RotorSources and FlowSamples, the coupling's bulk arrays: not
#     secret, their integrity already given by the signed metadata, and encryption would
#     add a pass over 242 kB at 50 Hz on the bridge, whose CPU is taken from the solver ranks.
#   Any other topic: access control on, so it needs a grant that names it (none does).
topic_rule() {  # name data_protection
    cat <<EOF
        <topic_rule>
          <topic_expression>$1</topic_expression>
          <enable_discovery_protection>true</enable_discovery_protection>
          <enable_liveliness_protection>true</enable_liveliness_protection>
          <enable_read_access_control>true</enable_read_access_control>
          <enable_write_access_control>true</enable_write_access_control>
          <metadata_protection_kind>SIGN</metadata_protection_kind>
          <data_protection_kind>$2</data_protection_kind>
        </topic_rule>
EOF
}
{
    cat <<EOF
<?xml version="1.0" encoding="UTF-8"?>
<!-- pilcfd lab governance, written by deploy/security/make-lab-ca.sh; the reasons for each
     protection kind are in that script and in docs/deploy.md ("Security"). -->
<dds xmlns:xsi="http://www.w3.org/2001/XMLSchema-instance"
     xsi:noNamespaceSchemaLocation="http://www.omg.org/spec/DDS-SECURITY/20170901/omg_shared_ca_governance.xsd">
  <domain_access_rules>
    <domain_rule>
      <domains>
        <id_range><min>0</min><max>230</max></id_range>
      </domains>
      <allow_unauthenticated_participants>false</allow_unauthenticated_participants>
      <enable_join_access_control>true</enable_join_access_control>
      <discovery_protection_kind>ENCRYPT</discovery_protection_kind>
      <liveliness_protection_kind>SIGN</liveliness_protection_kind>
      <rtps_protection_kind>NONE</rtps_protection_kind>
      <topic_access_rules>
EOF
    for t in pilcfd_PilotInput pilcfd_AircraftState pilcfd_SimCommand pilcfd_Telemetry; do
        topic_rule "$t" ENCRYPT
    done
    for t in pilcfd_RotorSources pilcfd_FlowSamples; do
        topic_rule "$t" NONE
    done
    topic_rule "*" ENCRYPT
    cat <<EOF
      </topic_access_rules>
    </domain_rule>
  </domain_access_rules>
</dds>
EOF
} > "$tmp/governance.xml"

# Permissions, one document per role. The programs' readers and writers are in the default
# partition (net/ sets none), and Cyclone checks a rule's partitions as well as its topics.
# Every rule names the default partition (the empty name) explicitly: Cyclone 0.10.2 also
# lets a rule without <partitions> match the default partition (tried in the lab), but
# stated, the grant says what it allows, and a partition a program might set one day is
# refused until a grant names it.
topics_xml() {
    local t
    for t in "$@"; do echo "              <topic>$t</topic>"; done
}
for r in "${roles[@]}"; do
    grants_of "$r"
    {
        cat <<EOF
<?xml version="1.0" encoding="UTF-8"?>
<!-- pilcfd lab permissions of role $r, written by deploy/security/make-lab-ca.sh. -->
<dds xmlns:xsi="http://www.w3.org/2001/XMLSchema-instance"
     xsi:noNamespaceSchemaLocation="http://www.omg.org/spec/DDS-SECURITY/20170901/omg_shared_ca_permissions.xsd">
  <permissions>
    <grant name="pilcfd-$r">
      <subject_name>CN=pilcfd-$r,O=pilcfd-lab</subject_name>
      <validity>
        <not_before>$not_before_xml</not_before>
        <not_after>$not_after_xml</not_after>
      </validity>
      <allow_rule>
        <domains>
          <id_range><min>0</min><max>230</max></id_range>
        </domains>
EOF
        if [[ -n "$pub" ]]; then
            echo "        <publish>"
            echo "          <topics>"
            # shellcheck disable=SC2086
            topics_xml $pub
            echo "          </topics>"
            echo "          <partitions><partition></partition></partitions>"
            echo "        </publish>"
        fi
        if [[ -n "$sub" ]]; then
            echo "        <subscribe>"
            echo "          <topics>"
            # shellcheck disable=SC2086
            topics_xml $sub
            echo "          </topics>"
            echo "          <partitions><partition></partition></partitions>"
            echo "        </subscribe>"
        fi
        cat <<EOF
      </allow_rule>
      <default>DENY</default>
    </grant>
  </permissions>
</dds>
EOF
    } > "$tmp/permissions-$r.xml"
done

# Sign the documents: S/MIME, clear text (-text), by the CA.
for doc in governance "${roles[@]/#/permissions-}"; do
    quiet openssl smime -sign -text -in "$tmp/$doc.xml" -out "$tmp/$doc.p7s" \
        -signer "$tmp/ca.pem" -inkey "$tmp/ca.key"
done

cat > "$tmp/validity.txt" <<EOF
not_before $not_before_xml UTC
not_after  $not_after_xml UTC
days       $days
roles      ${roles[*]}
EOF

# Into place. --force replaces the whole set: stale files of roles not made now go too.
if [[ $force -eq 1 ]]; then
    rm -f "$out"/ca.key "$out"/ca.pem "$out"/governance.* "$out"/validity.txt
    for r in "${ALL_ROLES[@]}"; do
        rm -f "$out/$r.key" "$out/$r.pem" "$out/permissions-$r.xml" "$out/permissions-$r.p7s" "$out/security-$r.xml" \
            "$out/cyclonedds-security-$r.xml"
    done
fi
chmod 600 "$tmp"/*.key
for f in ca.key ca.pem governance.xml governance.p7s validity.txt; do mv "$tmp/$f" "$out/$f"; done
for r in "${roles[@]}"; do
    for f in "$r.key" "$r.pem" "permissions-$r.xml" "permissions-$r.p7s"; do mv "$tmp/$f" "$out/$f"; done
    "$HERE/security-fragment.sh" "$out" "$r" > "$out/security-$r.xml"
    "$HERE/security-fragment.sh" --document "$out" "$r" > "$out/cyclonedds-security-$r.xml"
done
echo "make-lab-ca.sh: lab CA and roles (${roles[*]}) in $out, valid $not_before_xml .. $not_after_xml UTC"
