#!/usr/bin/env bash
# examples/seed_roads.toml in N shards with GNU parallel, then the merge. On this host:
#
#   examples/parallel.sh 8
#
# Across hosts (each with vbi on its PATH and this checkout at the same path, e.g. a shared
# file system), with one job per host at a time, each using that host's cores:
#
#   SSHLOGIN=host1,host2,host3 examples/parallel.sh 12
#
# A shard that failed can be re-run alone (`vbi study STUDY --shard K/N --out DIR` replaces its
# own output); `parallel --joblog` and `--resume-failed` do that for the ones that failed.
set -euo pipefail
n="${1:-4}"
study="${STUDY:-examples/seed_roads.toml}"
out="${OUT:-out/roads}"
mkdir -p "$out"
remote=()
if [[ -n "${SSHLOGIN:-}" ]]; then
    remote=(--sshlogin "$SSHLOGIN" --workdir "$PWD" -j1)
else
    # one shard at a time per host: each shard runs its tasks on every core
    remote=(-j1)
fi
seq 0 $((n - 1)) | parallel "${remote[@]}" --joblog "$out/joblog" --halt now,fail=1 \
    vbi study "$study" --shard {}/"$n" --out "$out/shard-{}"
vbi study merge "$out"/shard-* --out "$out-merged" --force
