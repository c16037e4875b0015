# The simulator service on the short test episode.
dds:
  profiles: ../../../configs/dds/loopback.xml
  domain: 0
evaluation: short.yaml
deadline_ms: 1000
fallback: idm
wait_for_policy_s: 10
