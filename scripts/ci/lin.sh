#!/usr/bin/env bash
# CI check of the linearization area:
#  1. the linearization, analysis and equilibria headers compile for float as firmware code
#     (-fno-exceptions -fno-rtti, double promotion an error);
#  2. `exoleg linearize --json` / `exoleg equilibria --json` give the issue's keys and the
#     paper's eq. 31 numbers, read back by Python's json module (independent of nlohmann).
set -euo pipefail
cd "$(dirname "${BASH_SOURCE[0]}")/../.."

tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT

echo "-- lin: headers build as float firmware code (-fno-exceptions -fno-rtti)"
cat >"$tmp/fw.cpp" <<'CPP'
#include "exoleg/linear/analysis.hpp"
#include "exoleg/linear/equilibria.hpp"
#include "exoleg/linear/linearize.hpp"
float probe(const exoleg::LegModel<float>& m) noexcept {
  const auto ss = exoleg::linearize_at_rest(m);
  const auto r = exoleg::analyze(ss);
  const auto eq = exoleg::try_equilibria(m, exoleg::Vector2<float>(1.0f, 0.5f));
  const auto ps = exoleg::paper_style_state_space(m);
  return r.controllability_gramian.sum() + static_cast<float>(r.controllability_rank.rank) +
         (eq.ok() ? eq.value().branch[0].angles.sum() : 0.0f) + ps.A.sum() +
         exoleg::max_ankle_torque(m, 0.0f);
}
CPP
c++ -std=c++17 -fsyntax-only -fno-exceptions -fno-rtti -Wall -Wextra -Wconversion \
  -Wsign-conversion -Wdouble-promotion -Wshadow -Wold-style-cast -Werror -Iinclude \
  -isystem /usr/include/eigen3 "$tmp/fw.cpp"

echo "-- lin: exoleg linearize / equilibria JSON"
cmake --preset test >/dev/null
cmake --build --preset test --target exoleg_cli >/dev/null
exe=build/test/src/exoleg
"$exe" linearize --height 1.9 --mass 90 --json >"$tmp/exact.json"
"$exe" linearize --height 1.9 --mass 90 --paper-style --paper-m11 1.0839 --json >"$tmp/paper.json"
"$exe" equilibria --height 1.9 --mass 90 --torque 0,0 --json >"$tmp/eq.json"
/usr/bin/python3 - "$tmp" <<'PY'
import json, sys
d = sys.argv[1]
exact = json.load(open(d + "/exact.json"))
paper = json.load(open(d + "/paper.json"))
eq = json.load(open(d + "/eq.json"))
want = {"state_order", "input_order", "operating_point", "A", "B", "C", "D", "eigenvalues",
        "controllability", "observability"}
assert set(exact) == want, set(exact) ^ want
assert set(paper) == want
assert exact["controllability"]["rank"] == 4 and exact["observability"]["rank"] == 4
assert all(e["re"] < 0 for e in exact["eigenvalues"])
A, B = paper["A"], paper["B"]
# eq. 31 (row 4 at its printed precision; A(4,4) as the paper's O2 prints it)
assert abs(A[3][0] + 50.1722) <= 5e-5 and abs(A[3][3] + 5.3049) <= 5e-5, A[3]
assert abs(B[3][1] - 17.6830) <= 5e-5 and abs(A[1][0] + 20.2072) <= 2e-3, (A[1], B[3])
assert set(eq) == {"torque", "equilibria", "max_ankle_torque"}
assert len(eq["equilibria"]) == 4 and sum(e["stable"] for e in eq["equilibria"]) == 1
assert abs(eq["max_ankle_torque"] - 2.8373) <= 5e-5
print("lin JSON checks passed")
PY
set +e
"$exe" equilibria --height 1.9 --mass 90 --torque 0,3 >"$tmp/out" 2>"$tmp/err"
rc=$?
set -e
if [ "$rc" -ne 2 ] || [ -s "$tmp/out" ]; then
  echo "equilibria beyond the limit torque: expected exit 2 and no stdout, got $rc" >&2
  exit 1
fi
echo "-- lin: all checks passed"
