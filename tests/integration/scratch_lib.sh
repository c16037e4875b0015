# shellcheck shell=bash
# Shared by the integration tests that need only a scratch folder (sourced): `work`, removed on
# exit however the test ends, and `fail`, which says what failed and exits non-zero. The tests
# that start services use services_lib.sh instead, whose cleanup also stops them.
work="$(mktemp -d)"
trap 'rm -rf "$work"' EXIT
fail() { echo "FAIL: $*" >&2; exit 1; }
