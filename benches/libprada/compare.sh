#!/usr/bin/env bash
# Held-out likelihood of capel's rule learner beside libPRADA's, on data neither saw:
# the push world by 3-fold cross-validation of train1000, and simulated furniture data
# (results/data: learn from the first N experiences of dataset 1, score datasets 2 and 3).
# Both learners' rules are scored by peer-push's independent nid_score.py (p_min 1e-10).
#
# Usage: benches/libprada/compare.sh MBRRL2_CHECKOUT WORK_DIR
#   MBRRL2_CHECKOUT: a checkout of libPRADA (github.com/shoefer/mbrrl2), built here into
#   WORK_DIR with RULELEARNER2 off and the flags its pre-C++11 code needs on gcc 12+;
#   the push world is read from $CAPEL_PUSH_WORLD (default ../shared/peer-push).
set -euo pipefail
root="$(cd "$(dirname "$0")/../.." && pwd)"
src="$(cd "$1" && pwd)"
mkdir -p "$2"
work="$(cd "$2" && pwd)"
push="${CAPEL_PUSH_WORLD:-$root/../shared/peer-push}"
capel="$root/target/release/capel"
furniture="$root/domains/furniture/domain.capel"

# libPRADA names its library after its directory.
lib="$work/mbrrl2"
if [ ! -x "$lib/runner/x.exe" ]; then
  rm -rf "$lib" && cp -r "$src" "$lib"
  sed -i 's/^RULELEARNER2 = 1/RULELEARNER2 = 0/' "$lib/make-config"
  export CXXFLAGS="-fpermissive -w -std=gnu++98 -fno-lifetime-dse -fno-strict-aliasing \
-fno-delete-null-pointer-checks -include unistd.h -include map -include cstring \
-include cstdlib -include algorithm -include climits"
  make -C "$lib/src/relational" >/dev/null
  mkdir -p "$lib/runner"
  cp "$root/benches/libprada/runner.cpp" "$lib/runner/main.cpp"
  printf 'BASE = ..\nLIBS += -l:mbrrl2.so\ninclude $(BASE)/make-generic\n' > "$lib/runner/Makefile"
  make -C "$lib/runner" >/dev/null
fi
(cd "$root" && cargo build --release --quiet)

# The splits.
python3 - "$push/train1000/data.jsonl" "$root/results/data" "$work" <<'PY'
import sys
push, data, work = sys.argv[1:]
lines = open(push).read().splitlines()
for f in range(3):
    with open(f"{work}/push-f{f}-train.jsonl", "w") as o:
        o.writelines(l + "\n" for i, l in enumerate(lines) if i % 3 != f)
    with open(f"{work}/push-f{f}-test.jsonl", "w") as o:
        o.writelines(l + "\n" for i, l in enumerate(lines) if i % 3 == f)
for sc in ["latches", "box-handle"]:
    first = open(f"{data}/{sc}-1.jsonl").read().splitlines()
    for n in [100, 300, len(first)]:
        with open(f"{work}/{sc}-{n}.jsonl", "w") as o:
            o.writelines(l + "\n" for l in first[:n])
    with open(f"{work}/{sc}-test.jsonl", "w") as o:
        for d in [2, 3]:
            o.write(open(f"{data}/{sc}-{d}.jsonl").read())
PY

# One case: both learners on TRAIN, both rule sets scored on TEST.
case_() {
  local name=$1 train=$2 test=$3 domain=$4 dir="$work/$1"
  mkdir -p "$dir"
  "$capel" convert "$train" --domain "$domain" -o "$dir/data.dat" --symbols "$dir/symbols.dat" 2>/dev/null
  (cd "$dir" && /usr/bin/time -f "%U" -o lp.time env LD_LIBRARY_PATH="$lib/lib" \
    "$lib/runner/x.exe" 0.5 1e-10 >lp.log 2>&1)
  /usr/bin/time -f "%U" -o "$dir/capel.time" "$capel" learn-rules "$train" --domain "$domain" \
    -o "$dir/capel.rules" 2>/dev/null
  for m in learned_rules.dat capel.rules; do
    python3 "$push/nid_score.py" "$dir/$m" "$test" --p-min 1e-10 --alpha 0.5 --json >"$dir/$m.json"
  done
}
for f in 0 1 2; do
  case_ "push-f$f" "$work/push-f$f-train.jsonl" "$work/push-f$f-test.jsonl" "$push/push.capel"
done
for sc in latches box-handle; do
  for n in 100 300 $(wc -l <"$root/results/data/$sc-1.jsonl"); do
    case_ "$sc-$n" "$work/$sc-$n.jsonl" "$work/$sc-test.jsonl" "$furniture"
  done
done

# The table.
python3 "$root/benches/libprada/table.py" "$work"
