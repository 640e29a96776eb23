#!/bin/sh
# sweep-slurm.sh - run a bpsim sweep as a Slurm job array plus a merge job (docs/batch.md):
#
#   scripts/sweep-slurm.sh [-n SHARDS] [-c CPUS] [-t TIME] [-p PARTITION] [-A ACCOUNT] \
#       [--dry-run] -- CASE --vary KEY=SPEC [...] [--set ...] -o DIR
#
# On the login node: `bpsim sweep ... --plan` writes DIR/plan.csv; then two job scripts:
#   DIR/slurm-array.sh  array task K of SHARDS runs
#                       bpsim sweep ... --shard K/SHARDS --resume -j $SLURM_CPUS_PER_TASK
#                       (a requeued or resubmitted task continues where it stopped)
#   DIR/slurm-merge.sh  bpsim merge DIR, after the whole array (afterany)
# and submits both with sbatch (--dry-run: writes them and prints the sbatch commands).
# A task exits 3 when one of its points failed (the row says why), 2 or 4 on bad input or
# an unwritable DIR: Slurm then marks it FAILED.  DIR must be on a file system every node
# sees.  Defaults: SHARDS = min(points, 32), CPUS = 1.
# BPSIM names the bpsim binary (default: bpsim on PATH, else build/bpsim next to scripts/).
set -eu
here=$(cd "$(dirname "$0")" && pwd)
me=sweep-slurm
. "$here/find-bpsim.sh"

shards=""; cpus=1; time_limit=""; partition=""; account=""; dry=""
while [ $# -gt 0 ]; do
  case $1 in
    -n) shards=$2; shift 2 ;;
    -c) cpus=$2; shift 2 ;;
    -t) time_limit=$2; shift 2 ;;
    -p) partition=$2; shift 2 ;;
    -A) account=$2; shift 2 ;;
    --dry-run) dry=1; shift ;;
    --) shift; break ;;
    -h|--help) sed -n '2,19p' "$0" | sed 's/^# \{0,1\}//'; exit 0 ;;
    *) echo "sweep-slurm: unknown option $1 (options come before --, the sweep after it)" >&2; exit 2 ;;
  esac
done
[ $# -gt 0 ] || { echo "sweep-slurm: give the sweep after --: -- CASE --vary KEY=SPEC ... -o DIR" >&2; exit 2; }
dir=""; prev=""
for a in "$@"; do
  if [ "$prev" = "-o" ] || [ "$prev" = "--output" ]; then dir=$a; fi
  prev=$a
done
[ -n "$dir" ] || { echo "sweep-slurm: the sweep needs -o DIR" >&2; exit 2; }

"$BPSIM" sweep "$@" --plan
n=$(($(wc -l < "$dir/plan.csv") - 1))
[ -n "$shards" ] || shards=32
[ "$shards" -le "$n" ] || shards=$n
[ "$shards" -ge 1 ] || shards=1
absdir=$(cd "$dir" && pwd)

# the sweep's arguments, each single-quoted for the job script
q() { printf "'%s'" "$(printf '%s' "$1" | sed "s/'/'\\\\''/g")"; }
args=""
for a in "$@"; do args="$args $(q "$a")"; done

{
  echo "#!/bin/sh"
  echo "#SBATCH --job-name=bpsim-sweep"
  echo "#SBATCH --array=1-$shards"
  echo "#SBATCH --cpus-per-task=$cpus"
  echo "#SBATCH --output=$absdir/slurm-%A_%a.out"
  [ -z "$time_limit" ] || echo "#SBATCH --time=$time_limit"
  [ -z "$partition" ] || echo "#SBATCH --partition=$partition"
  [ -z "$account" ] || echo "#SBATCH --account=$account"
  echo "# shard K of $shards of the sweep planned in $absdir/plan.csv ($n points)"
  echo "cd $(q "$(pwd)")"
  echo "exec $(q "$BPSIM") sweep$args --shard \"\${SLURM_ARRAY_TASK_ID:?run by sbatch}/$shards\" --resume -j \"\${SLURM_CPUS_PER_TASK:-1}\" --no-progress"
} > "$dir/slurm-array.sh"
{
  echo "#!/bin/sh"
  echo "#SBATCH --job-name=bpsim-merge"
  echo "#SBATCH --output=$absdir/slurm-merge-%j.out"
  [ -z "$partition" ] || echo "#SBATCH --partition=$partition"
  [ -z "$account" ] || echo "#SBATCH --account=$account"
  echo "exec $(q "$BPSIM") merge $(q "$absdir")"
} > "$dir/slurm-merge.sh"
chmod +x "$dir/slurm-array.sh" "$dir/slurm-merge.sh"

if [ -n "$dry" ]; then
  echo "sweep-slurm: wrote $dir/slurm-array.sh ($shards tasks) and $dir/slurm-merge.sh; submit with"
  echo "  jid=\$(sbatch --parsable $dir/slurm-array.sh) && sbatch --dependency=afterany:\$jid $dir/slurm-merge.sh"
  exit 0
fi
command -v sbatch >/dev/null 2>&1 || {
  echo "sweep-slurm: sbatch not found: run this on the cluster's login node (or --dry-run)" >&2; exit 2; }
jid=$(sbatch --parsable "$dir/slurm-array.sh")
jid=${jid%%;*}
mid=$(sbatch --parsable --dependency="afterany:$jid" "$dir/slurm-merge.sh")
echo "sweep-slurm: array job $jid ($shards tasks, $n points), merge job ${mid%%;*} -> $dir/sweep.csv"
