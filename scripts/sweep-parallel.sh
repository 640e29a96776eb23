#!/bin/sh
# sweep-parallel.sh - run a bpsim sweep as GNU parallel jobs (Debian package `parallel`),
# on this machine or across hosts, resumable at two levels (docs/batch.md):
#
#   scripts/sweep-parallel.sh [-j N] [--shards S] [-S SSHLOGIN]... [--retry-failed] \
#       -- CASE --vary KEY=SPEC [...] [--set ...] -o DIR
#
# 1. `bpsim sweep ... --plan` writes DIR/plan.csv (the manifest of the points);
# 2. GNU parallel runs S shard jobs `bpsim sweep ... --shard K/S --resume -j 1` (default
#    S = 4 x N, at most the number of points), N at a time per host, logging to
#    DIR/parallel.joblog; `--resume` there skips the shard jobs already finished, and
#    `--resume` of bpsim skips the points an interrupted shard had stored;
# 3. `bpsim merge DIR` joins the points into DIR/sweep.csv (same file as a serial sweep).
#
# Run the same command again after an interruption: nothing is lost or done twice.
# --retry-failed recomputes shards and points that failed (parallel --resume-failed,
# bpsim --retry-failed).  Across hosts (-S host1,-S host2 ..., passed to parallel's
# --sshlogin; ':' is this machine) every host needs bpsim at the same path and DIR on a
# shared file system (NFS): the jobs run in the current directory (--workdir .).
# Exit status: that of `bpsim merge` (0 all ok, 3 some point failed, 2 points missing).
# BPSIM names the bpsim binary (default: bpsim on PATH, else build/bpsim next to scripts/).
set -eu
here=$(cd "$(dirname "$0")" && pwd)
me=sweep-parallel
. "$here/find-bpsim.sh"
command -v parallel >/dev/null 2>&1 || {
  echo "sweep-parallel: GNU parallel not found: apt-get install parallel" >&2; exit 2; }

jobs=$(nproc 2>/dev/null || echo 1)
shards=""
retry=""
sshlogins=""
while [ $# -gt 0 ]; do
  case $1 in
    -j) jobs=$2; shift 2 ;;
    -j*) jobs=${1#-j}; shift ;;
    --shards) shards=$2; shift 2 ;;
    -S|--sshlogin) sshlogins="$sshlogins --sshlogin $2"; shift 2 ;;
    --retry-failed) retry=1; shift ;;
    --) shift; break ;;
    -h|--help) sed -n '2,24p' "$0" | sed 's/^# \{0,1\}//'; exit 0 ;;
    *) echo "sweep-parallel: unknown option $1 (options come before --, the sweep after it)" >&2; exit 2 ;;
  esac
done
[ $# -gt 0 ] || { echo "sweep-parallel: give the sweep after --: -- CASE --vary KEY=SPEC ... -o DIR" >&2; exit 2; }

# the output directory of the sweep (required: the shards and the merge share it)
dir=""
prev=""
for a in "$@"; do
  if [ "$prev" = "-o" ] || [ "$prev" = "--output" ]; then dir=$a; fi
  prev=$a
done
[ -n "$dir" ] || { echo "sweep-parallel: the sweep needs -o DIR" >&2; exit 2; }

"$BPSIM" sweep "$@" --plan
n=$(($(wc -l < "$dir/plan.csv") - 1))
[ -n "$shards" ] || shards=$((4 * jobs))
[ "$shards" -le "$n" ] || shards=$n
[ "$shards" -ge 1 ] || shards=1

resume_flag=--resume
bpsim_retry=""
if [ -n "$retry" ]; then resume_flag=--resume-failed; bpsim_retry=--retry-failed; fi
echo "sweep-parallel: $n points in $shards shard jobs, $jobs at a time${sshlogins:+ on$sshlogins} (joblog $dir/parallel.joblog)" >&2
# shellcheck disable=SC2086  # $sshlogins is a list of options
seq 1 "$shards" | parallel --will-cite -q -j "$jobs" --joblog "$dir/parallel.joblog" \
    $resume_flag $sshlogins ${sshlogins:+--workdir .} \
    "$BPSIM" sweep "$@" --shard "{}/$shards" --resume $bpsim_retry -j 1 --no-progress || true
exec "$BPSIM" merge "$dir"
