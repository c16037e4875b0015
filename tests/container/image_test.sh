#!/usr/bin/env bash
# The container image of deploy/Dockerfile, built and exercised. Not part of ctest: it needs a
# container engine, and a first build takes about 15 minutes on 2 cores (the package layer is
# cached after that). Builds the image as deploy/compose.yaml does, then, in a container on the
# host network with the NeuralMOVES data mounted as the compose file mounts it, evaluates two
# smoke scenarios with the nominal controller in process and through the image's own eco-spat,
# eco-policy and eco-simulator over DDS (`eco-eval --transport dds`), and requires the same
# results, trajectory digests included.
#
#   tests/container/image_test.sh [SHARED_DIR]
#
# SHARED_DIR holds data/neuralmoves (default: ../shared beside the checkout).
# ECO_CONTAINER_ENGINE: docker or podman (default: docker if installed, else podman). With
# podman the image is built in Docker's format (`--format docker`), which keeps the Dockerfile's
# SHELL. ECO_IMAGE: the tag (default eco-mrtl:latest, the compose file's). Extra build options
# (e.g. `--pull=never` for a base image imported by hand) go in ECO_BUILD_OPTIONS.
set -euo pipefail

root="$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)"
shared="$(cd "${1:-$root/../shared}" && pwd)"
engine="${ECO_CONTAINER_ENGINE:-}"
if [ -z "$engine" ]; then
  if command -v docker >/dev/null 2>&1; then engine=docker; else engine=podman; fi
fi
command -v "$engine" >/dev/null 2>&1 || { echo "image_test: no container engine ($engine)" >&2; exit 2; }
[ -d "$shared/data/neuralmoves" ] || { echo "image_test: $shared has no data/neuralmoves" >&2; exit 2; }
image="${ECO_IMAGE:-eco-mrtl:latest}"

build_options=(--network host)
[ "$engine" = podman ] && build_options+=(--format docker)
read -r -a extra <<< "${ECO_BUILD_OPTIONS:-}"
echo "== building $image with $engine" >&2
"$engine" build "${build_options[@]}" "${extra[@]+"${extra[@]}"}" -f "$root/deploy/Dockerfile" \
  -t "$image" "$root"

echo "== in the image: eco-eval in process and --transport dds" >&2
# The image's smoke suite (generated at build time) and the repository's comparison script, both
# under /opt/eco, the image's working folder.
"$engine" run --rm --network host \
  -v "$shared/data/neuralmoves:/opt/shared/data/neuralmoves:ro" "$image" bash -c '
  set -euo pipefail
  catalog=out/scenarios/smoke/catalog.csv
  out=$(mktemp -d)
  for transport in inprocess dds; do
    eco-eval --catalog "$catalog" --method nominal --filter "approach_id=a0001" \
      --transport "$transport" --quiet --out "$out/$transport.csv" >/dev/null
  done
  python3 tests/integration/same_results.py "$out/inprocess.csv" "$out/dds.csv" 2'
echo "image_test: $image passed" >&2
