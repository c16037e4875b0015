# shellcheck shell=bash
# Sourced by the tests that start services. sanitizer_reports DIR: fails (status 1), printing
# them, where a log under DIR holds an ASan, LSan or UBSan report. In the sanitizer tree a service
# that a sanitizer stops may have been running in the background, where no one reads its exit
# status; its log still says why.
sanitizer_reports() {
  local pattern='ERROR: (Address|Leak)Sanitizer|runtime error:' found
  found=$(grep -l -E "$pattern" "$1"/*.log 2>/dev/null || true)
  [ -z "$found" ] && return 0
  echo "FAIL: sanitizer reports in $found" >&2
  # shellcheck disable=SC2086  # one path per word
  grep -h -A 24 -E "$pattern" $found >&2
  return 1
}
