#!/usr/bin/env bash
# record_replay_test.sh BURROW CONFIG_DIR WORK_DIR: `burrow sim --record` writes a bag of the short
# corridor; `burrow replay` on it must reproduce every recorded planner decision.
set -euo pipefail
burrow=$1
config=$2
work=$3
rm -rf "${work}"
mkdir -p "${work}"
"${burrow}" sim "${config}/sim_corridor.yaml" --out "${work}/sim" --jobs 1 --quiet --record "${work}/run.bag"
test -s "${work}/run.bag"
"${burrow}" replay "${work}/run.bag" --config "${config}/local_planner.yaml" --out "${work}/replay"
/usr/bin/python3 - "${work}/replay/summary.json" <<'PY'
import json, sys
s = json.load(open(sys.argv[1]))
print(json.dumps(s, indent=1))
assert s["scans"] > 10, "too few scans replayed"
assert s["recorded_decisions_compared"] == s["scans"], "a scan without its recorded decision"
assert s["recorded_decisions_matched"] == s["recorded_decisions_compared"], "replay differs from the recording"
PY
