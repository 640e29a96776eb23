#!/bin/sh
# record-outputs.sh BPSIM DIR - run every shipped case (cases/*.ini: modes-* through
# `bpsim modes`, the others through `bpsim run`, coupling-fig8 also through `compare`)
# into DIR/<case>/, then strip what legitimately changes between runs (wall times) so two
# recordings can be compared with `diff -r`.  Used before and after a refactor to prove
# that the shipped cases' outputs are unchanged:
#     sh scripts/record-outputs.sh build/bpsim /tmp/before   (on the old tree)
#     sh scripts/record-outputs.sh build/bpsim /tmp/after    (on the new tree)
#     diff -r /tmp/before /tmp/after
set -eu
bpsim=$1
dir=$2
here=$(cd "$(dirname "$0")/.." && pwd)
mkdir -p "$dir"
for c in "$here"/cases/*.ini; do
    name=$(basename "$c" .ini)
    case $name in modes-*) cmd=modes ;; *) cmd=run ;; esac
    rm -rf "$dir/$name"
    "$bpsim" "$cmd" "$c" -o "$dir/$name" >"$dir/$name.stdout" 2>"$dir/$name.stderr" ||
        echo "exit $?" >>"$dir/$name.stderr"
done
rm -rf "$dir/coupling-fig8-compare"
"$bpsim" compare "$here/cases/coupling-fig8.ini" --delays 0,0.001,0.01 \
    -o "$dir/coupling-fig8-compare" >/dev/null 2>&1 || echo "compare failed" >&2
for m in 50 5; do
    rm -rf "$dir/modes-fig3-mu$m"
    "$bpsim" modes --kappa-o 0.05:10:400 --mu-r $m --modes 3 -o "$dir/modes-fig3-mu$m" \
        >/dev/null
done
# wall times and the timing columns of compare differ run to run; the checkout's path too
find "$dir" -name summary.json -exec sed -i -e '/"wall_time_s"/d' -e "s|$here/|REPO/|g" {} +
find "$dir" -name '*.stdout' -exec sed -i -e "s|$dir|DIR|g" -e 's/, [0-9.]* s\]/]/' {} +
find "$dir" -name compare.csv -exec sh -c 'for f; do
    awk -F, "NR==1{for(i=1;i<=NF;i++) if(\$i ~ /wall/) w=i} {if(w) \$w=\"\"; print}" OFS=, "$f" >"$f.x" && mv "$f.x" "$f"; done' sh {} +
