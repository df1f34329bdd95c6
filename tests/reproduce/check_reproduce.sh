#!/usr/bin/env bash
# Runs `exoleg reproduce --out DIR` and checks that it wrote every expected file: the CSV data
# of each experiment (with the simulate header and plausible row counts), the PNG figures 5-13
# and report.md with a section for each figure. Usage: check_reproduce.sh EXOLEG DIR
set -euo pipefail
exo="$1"
dir="$2"
rm -rf "$dir"
listing="$("$exo" reproduce --out "$dir")"
fail() { echo "check_reproduce: $*" >&2; exit 1; }
header="t,theta1,omega1,theta2,omega2,tau1,tau2,energy"
for t in 1 2 3; do
  for name in release knee_sweep ankle_sweep; do
    f="$dir/test${t}_${name}.csv"
    [ -s "$f" ] || fail "missing $f"
    [ "$(head -n1 "$f")" = "$header" ] || fail "$f: wrong header"
    rows=$(($(wc -l < "$f") - 1))
    # 10 s every 0.01 s: 1001 rows per run; a sweep holds 10 runs.
    want=1001
    [ "$name" = release ] || want=10010
    [ "$rows" -eq "$want" ] || fail "$f: $rows rows, expected $want"
    grep -q "$f" <<< "$listing" || fail "$f not listed on stdout"
  done
done
for n in 05 06 07 08 09 10 11 12 13; do
  f="$dir/figure_$n.png"
  [ -s "$f" ] || fail "missing $f"
  [ "$(head -c 8 "$f" | od -An -tx1 | tr -d ' \n')" = "89504e470d0a1a0a" ] || fail "$f is not a PNG"
done
r="$dir/report.md"
[ -s "$r" ] || fail "missing $r"
for n in 5 8 9 10 11 12 13; do
  grep -q "Figure.* $n" "$r" || grep -q "Figures $n-" "$r" || fail "report.md has no section for figure $n"
done
grep -q "MODEL.md item 7" "$r" || fail "report.md does not discuss the ankle-torque claim"
if ls "$dir" | grep -q '\.tmp'; then fail "temporary files left in $dir"; fi
echo "check_reproduce: all files present in $dir"
