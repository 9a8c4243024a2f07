#!/usr/bin/env bash
# Prints the <Security> element of a Cyclone DDS 0.10 configuration for one role of a lab
# made by make-lab-ca.sh:
#
#   security-fragment.sh CA_DIR ROLE > security-ROLE.xml
#   security-fragment.sh --document CA_DIR ROLE > cyclonedds-security-ROLE.xml
#
# The element names the role's identity (certificate, key), the CA (as identity CA and
# permissions CA), the governance and the role's permissions, all as absolute file: URIs,
# so the files must stay where CA_DIR is (or be copied to the same path on the host).
# Put it in a host's configuration inside <Domain>, or hand it to the namespace lab:
#   PILCFD_LAB_SECURITY_XML=CA_DIR/security-ROLE.xml deploy/lab/netns.sh dds-config HOST
# With --document, the same element in a configuration of its own (<CycloneDDS>, <Domain
# Id="any">): listed after a host's own configuration in CYCLONEDDS_URI
# ("file://HOST.xml,file://CA_DIR/cyclonedds-security-ROLE.xml"), Cyclone adds it to that
# configuration; that is how `pilcfd run --hosts` gives each role its identity.
# The plugins are Cyclone's built-in ones, by their default names (Debian's libddsc finds
# them in its own library folder), so no <Library> element is needed.
set -euo pipefail

die() { echo "security-fragment.sh: $*" >&2; exit 2; }

document=0
if [[ "${1:-}" == "--document" ]]; then document=1; shift; fi
[[ $# -eq 2 ]] || die "usage: security-fragment.sh [--document] CA_DIR ROLE"
dir="$(cd "$1" 2>/dev/null && pwd)" || die "CA_DIR '$1' is not a folder"
role="$2"
for f in ca.pem governance.p7s "$role.pem" "$role.key" "permissions-$role.p7s"; do
    [[ -r "$dir/$f" ]] || die "$dir/$f: missing or unreadable (make it with make-lab-ca.sh $dir --roles $role)"
done

element() {
    cat <<EOF
    <Security>
      <!-- role $role, from $dir (deploy/security/security-fragment.sh) -->
      <Authentication>
        <IdentityCA>file:$dir/ca.pem</IdentityCA>
        <IdentityCertificate>file:$dir/$role.pem</IdentityCertificate>
        <PrivateKey>file:$dir/$role.key</PrivateKey>
      </Authentication>
      <AccessControl>
        <PermissionsCA>file:$dir/ca.pem</PermissionsCA>
        <Governance>file:$dir/governance.p7s</Governance>
        <Permissions>file:$dir/permissions-$role.p7s</Permissions>
      </AccessControl>
      <Cryptographic/>
    </Security>
EOF
}
if [[ $document -eq 1 ]]; then
    cat <<EOF
<?xml version="1.0" encoding="UTF-8"?>
<!-- pilcfd: the <Security> of role $role, to follow a host's own configuration in
     CYCLONEDDS_URI (deploy/security/security-fragment.sh --document) -->
<CycloneDDS xmlns="https://cdds.io/config">
  <Domain Id="any">
EOF
    element
    cat <<EOF
  </Domain>
</CycloneDDS>
EOF
else
    element
fi
