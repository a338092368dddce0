#!/usr/bin/env bash
# Makes the DDS Security PKI of a wmr-hil session with openssl (docs/SECURITY.md has the steps
# for your own hosts, the threat model and how to rotate a certificate).
#
#   scripts/make-pki.sh OUTDIR [--components NAME[:ROLE],...] [--profiles BASE.xml]
#                              [--participant-profile NAME] [--days N] [--domains MIN-MAX]
#
# First run: an identity CA and a permissions CA (ECDSA P-256, self-signed), the governance
# document signed by the permissions CA, and for each component a key, a certificate issued by
# the identity CA, a permissions document signed by the permissions CA and a Fast DDS profiles
# file (BASE.xml, default config/dds/loopback.xml, with the security properties added to its
# participant profile). Later runs reuse the CAs in OUTDIR and (re)issue only the components
# named: that is how a certificate is rotated.
#
# OUTDIR/
#   identity_ca.pem  permissions_ca.pem  governance.xml  governance.p7s
#   private/identity_ca.key  private/permissions_ca.key   (the CAs' keys: no process reads them)
#   <component>/key.pem cert.pem permissions.xml permissions.p7s profiles.xml
#
# Roles (what a component may publish / subscribe; every other topic is denied):
#   plant, bridge-robot     publish wmr/sensor, wmr/ground_truth, wmr/health; subscribe wmr/command
#   controller, bridge-controller
#                           publish wmr/command, wmr/controller_state, wmr/health,
#                           wmr/parameter_answer; subscribe wmr/sensor, wmr/parameter_request
#   board                   (wmr-board-sim --publish-truth) publish wmr/ground_truth, wmr/health
#   recorder                publish wmr/health, wmr/recorder/status; subscribe every topic
#   launcher                (wmr-hil's collector, wmr-hil recorder, wmr-hil set) subscribe
#                           wmr/ground_truth, wmr/controller_state, wmr/health,
#                           wmr/recorder/status, wmr/parameter_answer; publish
#                           wmr/recorder/request, wmr/parameter_request
#   observer                subscribe every topic, publish nothing
#   latency                 (wmr-latency, a bench tool: never in a production PKI) publish and
#                           subscribe wmr/sensor, wmr/command and wmr/latency/*
#   replay                  (wmr-replay, which plays a recording back: it writes commands, so
#                           never in a PKI of a real robot) publish every wmr/ topic, subscribe
#                           wmr/command and wmr/parameter_answer (swap mode re-sends changes)
# A component's role is its name unless given as NAME:ROLE (e.g. intruder:observer).
set -euo pipefail

here=$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)
usage() { sed -n '2,37p' "${BASH_SOURCE[0]}" | sed 's/^# \{0,1\}//'; }
die() {
  echo "make-pki.sh: $*" >&2
  exit 2
}

out=""
components="plant,controller,recorder,bridge-robot,bridge-controller,board,launcher"
base="$here/../config/dds/loopback.xml"
participant_profile="wmr_participant"
days=365
domains="0-232"
while [ $# -gt 0 ]; do
  case "$1" in
    --components) components="${2:?--components needs a list}"; shift 2 ;;
    --profiles) base="${2:?--profiles needs a file}"; shift 2 ;;
    --participant-profile) participant_profile="${2:?--participant-profile needs a name}"; shift 2 ;;
    --days) days="${2:?--days needs a number}"; shift 2 ;;
    --domains) domains="${2:?--domains needs MIN-MAX}"; shift 2 ;;
    -h | --help) usage; exit 0 ;;
    -*) die "unknown option $1 (--help lists them)" ;;
    *) [ -z "$out" ] || die "one OUTDIR only (got '$out' and '$1')"; out="$1"; shift ;;
  esac
done
[ -n "$out" ] || { usage >&2; exit 2; }
command -v openssl >/dev/null || die "openssl not found (apt-get install openssl)"
[ -f "$base" ] || die "--profiles: '$base': no such file"
[[ "$days" =~ ^[1-9][0-9]*$ ]] || die "--days: '$days': must be a positive integer"
[[ "$domains" =~ ^([0-9]+)-([0-9]+)$ ]] || die "--domains: '$domains': expected MIN-MAX"
dmin=${BASH_REMATCH[1]}
dmax=${BASH_REMATCH[2]}
[ "$dmin" -le "$dmax" ] && [ "$dmax" -le 232 ] || die "--domains: '$domains': need MIN <= MAX <= 232"
grep -q "profile_name=\"$participant_profile\"" "$base" ||
  die "--profiles: '$base' has no participant profile '$participant_profile' (--participant-profile)"
grep -q "dds.sec." "$base" && die "--profiles: '$base' already sets dds.sec.* properties"

mkdir -p "$out/private"
chmod 700 "$out/private"
out=$(cd "$out" && pwd)
base=$(cd "$(dirname "$base")" && pwd)/$(basename "$base")
org="wmr-hil"

# Quiet openssl; its own message on failure.
ossl() {
  local log
  if ! log=$(openssl "$@" 2>&1); then
    echo "make-pki.sh: openssl $1 failed:" >&2
    echo "$log" >&2
    exit 1
  fi
}

# Dates of the validity in the permissions documents (UTC, the certificates' window).
not_before=$(date -u +%Y-%m-%dT%H:%M:%S)
not_after=$(date -u -d "+$days days" +%Y-%m-%dT%H:%M:%S)

make_ca() { # name, key usage
  local name=$1 usage=$2
  if [ -f "$out/private/$name.key" ] && [ -f "$out/$name.pem" ]; then
    echo "reusing $out/$name.pem"
    return
  fi
  ossl genpkey -algorithm EC -pkeyopt ec_paramgen_curve:P-256 -out "$out/private/$name.key"
  chmod 600 "$out/private/$name.key"
  ossl req -x509 -new -key "$out/private/$name.key" -sha256 -days "$days" \
    -subj "/O=$org/CN=wmr-hil $name" -out "$out/$name.pem" \
    -addext "basicConstraints=critical,CA:TRUE" -addext "keyUsage=critical,$usage" \
    -addext "subjectKeyIdentifier=hash"
  echo "made $out/$name.pem"
}

# The permissions CA signs the documents with S/MIME, so it also needs digitalSignature.
make_ca identity_ca "keyCertSign,cRLSign"
make_ca permissions_ca "keyCertSign,cRLSign,digitalSignature"

sign() { # in out: S/MIME clear-signed, text (Fast DDS verifies with PKCS7_TEXT)
  ossl smime -sign -text -in "$1" -out "$2" -signer "$out/permissions_ca.pem" \
    -inkey "$out/private/permissions_ca.key"
}

domains_xml="<domains><id_range><min>$dmin</min><max>$dmax</max></id_range></domains>"

if [ ! -f "$out/governance.p7s" ]; then
  # Every topic: readers and writers need permission, data and submessages are encrypted;
  # discovery and liveliness of secure endpoints are encrypted; no unauthenticated participant.
  cat >"$out/governance.xml" <<EOF
<?xml version="1.0" encoding="UTF-8"?>
<!-- wmr-hil governance (scripts/make-pki.sh): authentication, access control and encryption
     required on domains $domains. -->
<dds xmlns:xsi="http://www.w3.org/2001/XMLSchema-instance" xsi:noNamespaceSchemaLocation="omg_shared_ca_governance.xsd">
  <domain_access_rules>
    <domain_rule>
      $domains_xml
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
          <metadata_protection_kind>ENCRYPT</metadata_protection_kind>
          <data_protection_kind>ENCRYPT</data_protection_kind>
        </topic_rule>
      </topic_access_rules>
    </domain_rule>
  </domain_access_rules>
</dds>
EOF
  sign "$out/governance.xml" "$out/governance.p7s"
  echo "made $out/governance.p7s"
fi

topics_xml() { # topic...
  local t
  printf '<topics>'
  for t in "$@"; do printf '<topic>%s</topic>' "$t"; done
  printf '</topics>'
}

role_rules() { # role -> the <publish>/<subscribe> elements
  case "$1" in
    plant | bridge-robot)
      echo "<publish>$(topics_xml wmr/sensor wmr/ground_truth wmr/health)</publish>"
      echo "<subscribe>$(topics_xml wmr/command)</subscribe>" ;;
    controller | bridge-controller)
      echo "<publish>$(topics_xml wmr/command wmr/controller_state wmr/health wmr/parameter_answer)</publish>"
      echo "<subscribe>$(topics_xml wmr/sensor wmr/parameter_request)</subscribe>" ;;
    board)
      echo "<publish>$(topics_xml wmr/ground_truth wmr/health)</publish>" ;;
    recorder)
      echo "<publish>$(topics_xml wmr/health wmr/recorder/status)</publish>"
      echo "<subscribe>$(topics_xml '*')</subscribe>" ;;
    launcher)
      echo "<publish>$(topics_xml wmr/recorder/request wmr/parameter_request)</publish>"
      echo "<subscribe>$(topics_xml wmr/ground_truth wmr/controller_state wmr/health wmr/recorder/status wmr/parameter_answer)</subscribe>" ;;
    observer)
      echo "<subscribe>$(topics_xml '*')</subscribe>" ;;
    latency)
      echo "<publish>$(topics_xml wmr/sensor wmr/command 'wmr/latency/*')</publish>"
      echo "<subscribe>$(topics_xml wmr/sensor wmr/command 'wmr/latency/*')</subscribe>" ;;
    replay)
      echo "<publish>$(topics_xml wmr/sensor wmr/command wmr/ground_truth wmr/controller_state wmr/health wmr/parameter_request wmr/parameter_answer)</publish>"
      echo "<subscribe>$(topics_xml wmr/command wmr/parameter_answer)</subscribe>" ;;
    *) return 1 ;;
  esac
}

# The participant profile of BASE with a <propertiesPolicy> holding the security properties.
write_profiles() { # component dir
  local dir=$1
  awk -v profile="$participant_profile" -v dir="$dir" -v top="$out" '
    BEGIN { in_profile = 0; done = 0 }
    {
      print
      if (index($0, "profile_name=\"" profile "\"") > 0) in_profile = 1
      if (in_profile && !done && $0 ~ /<rtps>/) {
        print "        <!-- DDS Security (scripts/make-pki.sh): authentication, access control, encryption -->"
        print "        <propertiesPolicy>"
        print "          <properties>"
        n = split("dds.sec.auth.plugin=builtin.PKI-DH" \
          "|dds.sec.auth.builtin.PKI-DH.identity_ca=file://" top "/identity_ca.pem" \
          "|dds.sec.auth.builtin.PKI-DH.identity_certificate=file://" dir "/cert.pem" \
          "|dds.sec.auth.builtin.PKI-DH.private_key=file://" dir "/key.pem" \
          "|dds.sec.access.plugin=builtin.Access-Permissions" \
          "|dds.sec.access.builtin.Access-Permissions.permissions_ca=file://" top "/permissions_ca.pem" \
          "|dds.sec.access.builtin.Access-Permissions.governance=file://" top "/governance.p7s" \
          "|dds.sec.access.builtin.Access-Permissions.permissions=file://" dir "/permissions.p7s" \
          "|dds.sec.crypto.plugin=builtin.AES-GCM-GMAC", props, "|")
        for (i = 1; i <= n; i++) {
          eq = index(props[i], "=")
          printf "            <property><name>%s</name><value>%s</value></property>\n", substr(props[i], 1, eq - 1), substr(props[i], eq + 1)
        }
        print "          </properties>"
        print "        </propertiesPolicy>"
        done = 1
      }
    }
    END { if (!done) exit 3 }
  ' "$base" >"$dir/profiles.xml" || die "could not add the properties to '$base' (no <rtps> in profile $participant_profile)"
}

IFS=',' read -r -a list <<<"$components"
for entry in "${list[@]}"; do
  name=${entry%%:*}
  role=${entry#*:}
  [[ "$name" =~ ^[a-z0-9][a-z0-9-]*$ ]] || die "--components: '$name': lower-case letters, digits and '-' only"
  [[ "$name" != private ]] || die "--components: 'private' is the CAs' folder"
  role_rules "$role" >/dev/null || die "--components: '$entry': unknown role '$role' (roles: plant, bridge-robot, controller, bridge-controller, board, recorder, launcher, observer, latency, replay)"
  dir="$out/$name"
  mkdir -p "$dir"
  # A new key every time: rotating a certificate also rotates its key.
  ossl genpkey -algorithm EC -pkeyopt ec_paramgen_curve:P-256 -out "$dir/key.pem.new"
  chmod 600 "$dir/key.pem.new"
  ossl req -new -key "$dir/key.pem.new" -subj "/O=$org/CN=$name" -out "$dir/cert.csr"
  ossl x509 -req -in "$dir/cert.csr" -CA "$out/identity_ca.pem" -CAkey "$out/private/identity_ca.key" \
    -CAcreateserial -CAserial "$out/private/identity_ca.srl" -sha256 -days "$days" \
    -extfile <(printf 'basicConstraints=critical,CA:FALSE\nkeyUsage=critical,digitalSignature,keyAgreement\n') \
    -out "$dir/cert.pem.new"
  rm -f "$dir/cert.csr"
  mv "$dir/key.pem.new" "$dir/key.pem"
  mv "$dir/cert.pem.new" "$dir/cert.pem"
  subject=$(openssl x509 -in "$dir/cert.pem" -noout -subject -nameopt RFC2253 | sed 's/^subject=//')
  cat >"$dir/permissions.xml" <<EOF
<?xml version="1.0" encoding="UTF-8"?>
<!-- wmr-hil permissions of '$name' (role $role), scripts/make-pki.sh -->
<dds xmlns:xsi="http://www.w3.org/2001/XMLSchema-instance" xsi:noNamespaceSchemaLocation="omg_shared_ca_permissions.xsd">
  <permissions>
    <grant name="$name">
      <subject_name>$subject</subject_name>
      <validity><not_before>$not_before</not_before><not_after>$not_after</not_after></validity>
      <allow_rule>
        $domains_xml
        $(role_rules "$role" | sed '2,$s/^/        /')
      </allow_rule>
      <default>DENY</default>
    </grant>
  </permissions>
</dds>
EOF
  sign "$dir/permissions.xml" "$dir/permissions.p7s"
  write_profiles "$dir"
  echo "issued $dir ($subject, role $role, $days days)"
done
