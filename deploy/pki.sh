#!/usr/bin/env bash
# The public-key infrastructure of a secure gwnav domain (DDS Security, profile "secure"): a CA
# for identities and one for permissions, a certificate and key per role, and the signed
# governance (how each topic is protected) and permissions (who may publish and subscribe what).
#
# Usage:
#   deploy/pki.sh create --out DIR [--ca-dir CADIR] [--days N] [--ca-days N]
#                        [--not-before DATE --not-after DATE] [--domains MIN-MAX]
#                        [--hosts NAME,NAME,...] [--force]
#   deploy/pki.sh check  DIR
#
# create writes DIR (hand it to the machines: it holds every role's key and no CA key) and keeps
# the two CA keys in CADIR (default DIR-ca, mode 0700: keep it offline). A CADIR that already holds
# the CAs is reused, so `create` again renews the roles' certificates without changing the CAs
# every machine trusts. Certificates and grants are valid for --days (default 365) from now, or
# from --not-before to --not-after (any date GNU date reads, UTC); the CAs for --ca-days (3650).
# Grants cover DDS domains --domains (default 0-232). --force replaces an existing DIR.
# --hosts gives every machine its own keys: DIR/NAME/ is a complete folder for machine NAME
# (certificate subjects O=gwnav,OU=NAME,CN=role), and the permissions grant each host's subjects,
# so a key copied off one machine is not a key of the others. Hand each machine only its folder.
# check verifies DIR (each host folder of a --hosts DIR): every role's certificate against the
# identity CA and the clock, its key against its certificate, and the governance and
# permissions signatures; exit 1 on a problem.
#
# Roles and what they may do (only testbench and teleop may command the wire, only the
# manipulator hears the commands, the monitor only reads):
#   learner      publishes PolicyWeights, TrainingStats, ActorControl, IngestGate; reads the actors' topics
#   actor        publishes EpisodeChunk, ActorStatus, EvalResult; reads PolicyWeights etc.
#   tracker      publishes TrackingPoints; reads FluoroFrame
#   testbench    publishes ManipulatorCommand, BenchEpisodeChunk; reads tracking, state, weights
#   manipulator  publishes ManipulatorState; reads ManipulatorCommand, TrackingPoints
#   teleop       publishes ManipulatorCommand; reads ManipulatorState
#   twin         publishes FluoroFrame (the digital twin's C-arm)
#   monitor      reads every topic but ManipulatorCommand, publishes nothing
set -euo pipefail

usage() { awk 'NR > 1 && /^#/ { sub(/^# ?/, ""); print; next } NR > 1 { exit }' "${BASH_SOURCE[0]}"; }
die_usage() { echo "pki.sh: $*" >&2; usage >&2; exit 2; }
die() { echo "pki.sh: $*" >&2; exit 1; }
log() { printf '[pki] %s\n' "$*"; }

command -v openssl >/dev/null || die "openssl not found (Debian package openssl)"

rl=gw/rl tb=gw/tb
all_topics="$rl/EpisodeChunk $rl/BenchEpisodeChunk $rl/PolicyWeights $rl/ActorStatus \
$rl/ActorControl $rl/EvalResult $rl/TrainingStats $rl/IngestGate $tb/FluoroFrame $tb/TrackingPoints \
$tb/ManipulatorCommand $tb/ManipulatorState"
roles="learner actor tracker testbench manipulator teleop twin monitor"
publishes() {
  case "$1" in
    learner) echo "$rl/PolicyWeights $rl/TrainingStats $rl/ActorControl $rl/IngestGate" ;;
    actor) echo "$rl/EpisodeChunk $rl/ActorStatus $rl/EvalResult" ;;
    tracker) echo "$tb/TrackingPoints" ;;
    testbench) echo "$tb/ManipulatorCommand $rl/BenchEpisodeChunk" ;;
    manipulator) echo "$tb/ManipulatorState" ;;
    teleop) echo "$tb/ManipulatorCommand" ;;
    twin) echo "$tb/FluoroFrame" ;;
    monitor) echo "" ;;
  esac
}
subscribes() {
  case "$1" in
    learner) echo "$rl/EpisodeChunk $rl/BenchEpisodeChunk $rl/ActorStatus $rl/EvalResult" ;;
    actor) echo "$rl/PolicyWeights $rl/ActorControl $rl/TrainingStats $rl/IngestGate" ;;
    tracker) echo "$tb/FluoroFrame" ;;
    testbench) echo "$tb/TrackingPoints $tb/ManipulatorState $tb/FluoroFrame $rl/PolicyWeights" ;;
    manipulator) echo "$tb/ManipulatorCommand $tb/TrackingPoints" ;;
    teleop) echo "$tb/ManipulatorState" ;;
    twin) echo "" ;;
    monitor) for t in $all_topics; do [[ $t == "$tb/ManipulatorCommand" ]] || printf '%s ' "$t"; done ;;
  esac
}

# ---- governance: first matching rule wins --------------------------------------------------
# The wire commands and the device's state are encrypted, payload and submessages alike. Every
# other topic's payload is encrypted too and its submessages signed (AES-GMAC), so nobody
# without a key can read, inject or alter training data. A signed-only payload would be
# cheaper for the 1.2 MB weights, but Fast DDS 2.9.1 cannot decode it: with
# data_protection_kind SIGN the learner logged "Error decoding encoded payload" for every
# ActorStatus and saw no actor at all (2-actor cluster), while ENCRYPT works. Endpoint
# discovery is encrypted too; the topic names are still readable in the handshake, which carries
# each participant's signed permissions document (that is how DDS Security works), so they are
# no secret.
topic_rule() {  # expression metadata-protection-kind data-protection-kind
  cat <<EOF
        <topic_rule>
          <topic_expression>$1</topic_expression>
          <enable_discovery_protection>true</enable_discovery_protection>
          <enable_liveliness_protection>true</enable_liveliness_protection>
          <enable_read_access_control>true</enable_read_access_control>
          <enable_write_access_control>true</enable_write_access_control>
          <metadata_protection_kind>$2</metadata_protection_kind>
          <data_protection_kind>$3</data_protection_kind>
        </topic_rule>
EOF
}
governance_xml() {  # min max
  cat <<EOF
<?xml version="1.0" encoding="UTF-8"?>
<dds xmlns:xsi="http://www.w3.org/2001/XMLSchema-instance"
     xsi:noNamespaceSchemaLocation="omg_shared_ca_governance.xsd">
  <domain_access_rules>
    <domain_rule>
      <domains><id_range><min>$1</min><max>$2</max></id_range></domains>
      <allow_unauthenticated_participants>false</allow_unauthenticated_participants>
      <enable_join_access_control>true</enable_join_access_control>
      <discovery_protection_kind>ENCRYPT</discovery_protection_kind>
      <liveliness_protection_kind>SIGN</liveliness_protection_kind>
      <rtps_protection_kind>SIGN</rtps_protection_kind>
      <topic_access_rules>
$(topic_rule "$tb/ManipulatorCommand" ENCRYPT ENCRYPT)
$(topic_rule "$tb/ManipulatorState" ENCRYPT ENCRYPT)
$(topic_rule "*" SIGN ENCRYPT)
      </topic_access_rules>
    </domain_rule>
  </domain_access_rules>
</dds>
EOF
}

topics_xml() {  # element topics...
  local element=$1; shift
  [[ $# -gt 0 ]] || return 0
  printf '          <%s>\n            <topics>\n' "$element"
  for t in "$@"; do printf '              <topic>%s</topic>\n' "$t"; done
  printf '            </topics>\n          </%s>\n' "$element"
}
permissions_xml() {  # min max not_before not_after role=subject...
  local min=$1 max=$2 from=$3 until=$4; shift 4
  cat <<EOF
<?xml version="1.0" encoding="UTF-8"?>
<dds xmlns:xsi="http://www.w3.org/2001/XMLSchema-instance"
     xsi:noNamespaceSchemaLocation="omg_shared_ca_permissions.xsd">
  <permissions>
EOF
  local entry role subject grant
  for entry in "$@"; do  # GRANT_NAME:ROLE=SUBJECT
    grant=${entry%%:*} entry=${entry#*:}
    role=${entry%%=*} subject=${entry#*=}
    # shellcheck disable=SC2046  # the topic lists are words on purpose
    cat <<EOF
    <grant name="$grant">
      <subject_name>$subject</subject_name>
      <validity><not_before>$from</not_before><not_after>$until</not_after></validity>
      <allow_rule>
        <domains><id_range><min>$min</min><max>$max</max></id_range></domains>
$(topics_xml publish $(publishes "$role"))
$(topics_xml subscribe $(subscribes "$role"))
      </allow_rule>
      <default>DENY</default>
    </grant>
EOF
  done
  printf '  </permissions>\n</dds>\n'
}

# ---- create --------------------------------------------------------------------------------
create() {
  local out="" ca_dir="" days=365 ca_days=3650 not_before="" not_after="" domains="0-232" force=0
  local host_list=""
  while [[ $# -gt 0 ]]; do
    case "$1" in
      --out|--ca-dir|--days|--ca-days|--not-before|--not-after|--domains|--hosts)
        [[ $# -ge 2 && -n "$2" ]] || die_usage "$1 expects a value"
        case "$1" in
          --out) out=$2 ;; --ca-dir) ca_dir=$2 ;; --days) days=$2 ;; --ca-days) ca_days=$2 ;;
          --not-before) not_before=$2 ;; --not-after) not_after=$2 ;; --domains) domains=$2 ;;
          --hosts) host_list=$2 ;;
        esac
        shift 2 ;;
      --force) force=1; shift ;;
      -h|--help) usage; exit 0 ;;
      *) die_usage "unknown argument '$1'" ;;
    esac
  done
  [[ -n "$out" ]] || die_usage "create needs --out DIR"
  out=${out%/}
  [[ -n "$ca_dir" ]] || ca_dir="$out-ca"
  [[ "$days" =~ ^[1-9][0-9]*$ ]] || die_usage "--days expects a positive integer, got '$days'"
  [[ "$ca_days" =~ ^[1-9][0-9]*$ ]] || die_usage "--ca-days expects a positive integer, got '$ca_days'"
  [[ "$domains" =~ ^([0-9]+)-([0-9]+)$ ]] || die_usage "--domains expects MIN-MAX, got '$domains'"
  local min=${BASH_REMATCH[1]} max=${BASH_REMATCH[2]}
  (( min <= max && max <= 232 )) || die_usage "--domains must lie in 0-232 with MIN <= MAX, got '$domains'"
  [[ -z "$not_before" && -z "$not_after" ]] || [[ -n "$not_before" && -n "$not_after" ]] ||
    die_usage "--not-before and --not-after go together"
  local hosts=("") host  # one folder, DIR itself, unless --hosts names machines
  if [[ -n "$host_list" ]]; then
    IFS=, read -r -a hosts <<< "$host_list"
    for host in "${hosts[@]}"; do
      [[ "$host" =~ ^[A-Za-z0-9][A-Za-z0-9.-]{0,62}$ ]] ||
        die_usage "--hosts expects names of letters, digits, '.' and '-', got '$host'"
    done
    [[ $(printf '%s\n' "${hosts[@]}" | sort | uniq -d) == "" ]] || die_usage "--hosts names a host twice"
  fi

  local from_s until_s
  if [[ -n "$not_before" ]]; then
    from_s=$(date -u -d "$not_before" +%s 2>/dev/null) || die_usage "--not-before: cannot read date '$not_before'"
    until_s=$(date -u -d "$not_after" +%s 2>/dev/null) || die_usage "--not-after: cannot read date '$not_after'"
    (( from_s < until_s )) || die_usage "--not-before must be before --not-after"
  else
    from_s=$(( $(date -u +%s) - 60 ))  # a minute of slack for clocks a little behind
    until_s=$(( from_s + 60 + days * 86400 ))
  fi
  if [[ -e "$out" ]]; then
    [[ $force -eq 1 ]] || die "$out exists (--force replaces it)"
    rm -rf -- "$out"
  fi

  local work
  work=$(mktemp -d)
  trap 'rm -rf -- "$work"' RETURN
  mkdir -p "$out" "$ca_dir"
  chmod 700 "$ca_dir"

  # The CAs: reused when CADIR has them.
  local ca
  for ca in identity_ca permissions_ca; do
    if [[ -f "$ca_dir/$ca.key" && -f "$ca_dir/$ca.pem" ]]; then
      log "reusing $ca_dir/$ca.pem"
    else
      (umask 077; openssl ecparam -name prime256v1 -genkey -noout -out "$ca_dir/$ca.key")
      openssl req -x509 -new -sha256 -key "$ca_dir/$ca.key" -days "$ca_days" \
        -subj "/O=gwnav/CN=gwnav ${ca/_/ }" -out "$ca_dir/$ca.pem" \
        -addext basicConstraints=critical,CA:TRUE \
        -addext keyUsage=critical,keyCertSign,cRLSign,digitalSignature
      log "new $ca: $ca_dir/$ca.pem"
    fi
    cp "$ca_dir/$ca.pem" "$work/$ca.pem"
  done

  # `openssl ca` is the one command that takes explicit validity dates.
  cat > "$work/ca.cnf" <<EOF
[ ca ]
default_ca = role_ca
[ role_ca ]
database = $work/index.txt
new_certs_dir = $work
serial = $work/serial
default_md = sha256
policy = any_name
unique_subject = no
copy_extensions = none
x509_extensions = role_cert
[ any_name ]
organizationName = supplied
organizationalUnitName = optional
commonName = supplied
[ role_cert ]
basicConstraints = critical,CA:FALSE
keyUsage = critical,digitalSignature,keyAgreement
EOF
  : > "$work/index.txt"
  openssl rand -hex 16 > "$work/serial"
  local start end
  start=$(date -u -d "@$from_s" +%Y%m%d%H%M%SZ) end=$(date -u -d "@$until_s" +%Y%m%d%H%M%SZ)

  local role grants=() folder subject grant
  for host in "${hosts[@]}"; do
    folder=$out${host:+/$host}
    for role in $roles; do
      mkdir -p "$folder/roles/$role"
      (umask 077; openssl ecparam -name prime256v1 -genkey -noout -out "$folder/roles/$role/key.pem")
      subject="/O=gwnav${host:+/OU=$host}/CN=$role" grant="gwnav_$role${host:+_$host}"
      openssl req -new -sha256 -key "$folder/roles/$role/key.pem" -subj "$subject" \
        -out "$work/$role.csr"
      openssl ca -batch -notext -config "$work/ca.cnf" -cert "$ca_dir/identity_ca.pem" \
        -keyfile "$ca_dir/identity_ca.key" -startdate "$start" -enddate "$end" \
        -in "$work/$role.csr" -out "$folder/roles/$role/cert.pem" 2>"$work/ca.log" ||
        { cat "$work/ca.log" >&2; die "could not sign the certificate of $role${host:+ on $host}"; }
      grants+=("$grant:$role=$(openssl x509 -in "$folder/roles/$role/cert.pem" -noout -subject -nameopt RFC2253 | sed 's/^subject=//')")
    done
  done

  governance_xml "$min" "$max" > "$work/governance.xml"
  permissions_xml "$min" "$max" "$(date -u -d "@$from_s" +%Y-%m-%dT%H:%M:%S)" \
    "$(date -u -d "@$until_s" +%Y-%m-%dT%H:%M:%S)" "${grants[@]}" > "$work/permissions.xml"
  local doc
  for doc in governance permissions; do
    openssl smime -sign -text -in "$work/$doc.xml" -out "$work/$doc.p7s" \
      -signer "$ca_dir/permissions_ca.pem" -inkey "$ca_dir/permissions_ca.key"
  done
  # Every folder holds the CAs and the signed documents (and readable copies of them; the
  # plugins read only the .p7s): the permissions grant the subjects of every host.
  for host in "${hosts[@]}"; do
    folder=$out${host:+/$host}
    cp "$work/identity_ca.pem" "$work/permissions_ca.pem" "$work/governance.p7s" \
      "$work/permissions.p7s" "$work/governance.xml" "$work/permissions.xml" "$folder/"
  done
  [[ -n "$host_list" ]] && log "one folder per host in $out: ${hosts[*]}"
  log "wrote $out: roles $roles; valid $(date -u -d "@$from_s" '+%F %T') to $(date -u -d "@$until_s" '+%F %T') UTC, domains $min-$max"
  log "CA keys in $ca_dir: keep them off the bench machines"
}

# ---- check ---------------------------------------------------------------------------------
check() {
  [[ $# -eq 1 ]] || die_usage "check expects the PKI folder"
  local dir=${1%/} problems=0 role file
  if [[ ! -e "$dir/identity_ca.pem" ]] && compgen -G "$dir/*/identity_ca.pem" >/dev/null; then
    local host_dir failed=0  # a --hosts folder: each host's folder in turn
    for host_dir in "$dir"/*/; do
      [[ -f "$host_dir/identity_ca.pem" ]] || continue
      echo "== host $(basename "$host_dir")"
      (check "${host_dir%/}") || failed=$((failed + 1))
    done
    (( failed == 0 )) || die "$failed host folders of $dir have problems"
    return 0
  fi
  for file in identity_ca.pem permissions_ca.pem governance.p7s permissions.p7s; do
    [[ -f "$dir/$file" ]] || { echo "MISSING $dir/$file"; problems=$((problems + 1)); }
  done
  [[ $problems -eq 0 ]] || die "$dir is not a complete PKI folder ($problems files missing)"
  for doc in governance permissions; do
    if openssl smime -verify -in "$dir/$doc.p7s" -CAfile "$dir/permissions_ca.pem" \
         -out /dev/null 2>/dev/null; then
      echo "ok      $doc.p7s signed by permissions_ca.pem"
    else
      echo "BAD     $doc.p7s: signature does not verify against permissions_ca.pem"
      problems=$((problems + 1))
    fi
  done
  for role in $roles; do
    local cert="$dir/roles/$role/cert.pem" key="$dir/roles/$role/key.pem" why=""
    if [[ ! -f "$cert" || ! -f "$key" ]]; then
      why="certificate or key missing"
    elif ! openssl verify -CAfile "$dir/identity_ca.pem" "$cert" >/dev/null 2>&1; then
      why="not signed by identity_ca.pem, or outside its validity ($(openssl x509 -in "$cert" -noout -startdate -enddate | tr '\n' ' '))"
    elif [[ "$(openssl pkey -in "$key" -pubout 2>/dev/null)" != "$(openssl x509 -in "$cert" -noout -pubkey)" ]]; then
      why="key.pem does not belong to cert.pem"
    fi
    if [[ -n "$why" ]]; then
      echo "BAD     $role: $why"
      problems=$((problems + 1))
    else
      echo "ok      $role until $(openssl x509 -in "$cert" -noout -enddate | sed 's/^notAfter=//')"
    fi
  done
  [[ $problems -eq 0 ]] || die "$problems problems in $dir"
}

command=${1:-}
[[ -n "$command" ]] || die_usage "no command (create, check)"
shift
case "$command" in
  create) create "$@" ;;
  check) check "$@" ;;
  -h|--help) usage ;;
  *) die_usage "unknown command '$command'" ;;
esac
