# scripts/find-bpsim.sh - sourced by the cluster scripts (sweep-parallel.sh, sweep-slurm.sh):
# sets BPSIM to an absolute path of the bpsim binary: $BPSIM if set, else bpsim on PATH,
# else build/bpsim next to scripts/.  Needs $here (the scripts/ directory) and $me (the
# caller's name, for the message); exits 2 when there is no executable there.
if [ -z "${BPSIM:-}" ]; then
  if command -v bpsim >/dev/null 2>&1; then BPSIM=$(command -v bpsim)
  else BPSIM="$here/../build/bpsim"; fi
fi
case $BPSIM in /*) ;; *) BPSIM="$(pwd)/$BPSIM" ;; esac
[ -x "$BPSIM" ] || { echo "$me: bpsim not found at $BPSIM (make, or set BPSIM)" >&2; exit 2; }
