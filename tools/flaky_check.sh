#!/usr/bin/env bash
# Run tests N times in a row, each test file as its own series, and count the failures.
#   tools/flaky_check.sh [--hogs K] [--nice N] [--json FILE] [N] [test paths...]
# default: 20 runs of test/ros/test_ros_faults.py, then 20 of test/ros/test_ros_closed_loop.py,
# no CPU hogs (the machine's own load), nice 5. --hogs K starts K busy loops (`yes > /dev/null`)
# for the whole series, killed by their PIDs on exit (also on failure and Ctrl-C).
# Every run's log stays in $LOGS (default out/flaky), and a failed run's pytest temporary
# directory too ($LOGS/<file>.run<i>.tmp: the bags and node logs a failure leaves; removed when
# the run passed); --json writes runs, failures, the failing tests and the commit per file.
# Exit 0 only if every run passed.
set -uo pipefail
cd "$(dirname "${BASH_SOURCE[0]}")/.."
HOGS=0 NICE=5 JSON=""
while (($#)); do
    case $1 in
        --hogs) HOGS=$2; shift 2 ;;
        --nice) NICE=$2; shift 2 ;;
        --json) JSON=$2; shift 2 ;;
        *) break ;;
    esac
done
N=${1:-20}
shift || true
TESTS=("$@")
((${#TESTS[@]})) || TESTS=(test/ros/test_ros_faults.py test/ros/test_ros_closed_loop.py)
LOGS=${LOGS:-out/flaky}
mkdir -p "$LOGS"
HOG_PIDS=()
trap '((${#HOG_PIDS[@]})) && kill "${HOG_PIDS[@]}" 2>/dev/null' EXIT
trap 'exit 130' INT TERM
for _ in $(seq 1 "$HOGS"); do
    yes > /dev/null & HOG_PIDS+=($!)
done
commit=${COMMIT:-$(git rev-parse --short HEAD)$(git diff --quiet HEAD -- . || echo "+dirty")}
summary="$LOGS/summary.tsv"
: > "$summary"
total_failed=0
for test in "${TESTS[@]}"; do
    name=$(basename "$test" .py)
    failed=0
    for i in $(seq 1 "$N"); do
        log="$LOGS/$name.run$i.log"
        start=$SECONDS
        nice -n "$NICE" env -u ROS_STATIC_PEERS -u ROS_LOCALHOST_ONLY -u RMW_IMPLEMENTATION \
            FASTDDS_BUILTIN_TRANSPORTS=SHM ROS_AUTOMATIC_DISCOVERY_RANGE=SYSTEM_DEFAULT \
            .venv/bin/python -m pytest -q -p no:cacheprovider -rf --basetemp "$LOGS/$name.run$i.tmp" "$test" > "$log" 2>&1
        rc=$?
        ((rc == 0)) && rm -rf "$LOGS/$name.run$i.tmp"
        failing=$(grep -oE '^FAILED [^ ]+' "$log" | cut -d' ' -f2 | tr '\n' ' ')
        ((rc == 0)) || failed=$((failed + 1))
        printf '%s\t%d\t%d\t%d\t%s\n' "$name" "$i" "$rc" $((SECONDS - start)) "$failing" >> "$summary"
        echo "$name run $i: exit $rc in $((SECONDS - start)) s: $(tail -n 1 "$log") ${failing}"
    done
    echo "$name: $failed of $N runs failed (logs: $LOGS/$name.run*.log)"
    total_failed=$((total_failed + failed))
done
if [[ -n $JSON ]]; then
    .venv/bin/python - "$summary" "$JSON" "$commit" "$HOGS" "$NICE" <<'EOF'
import datetime, json, sys
from pathlib import Path
summary, out, commit, hogs, nice = sys.argv[1:]
files = {}
for line in Path(summary).read_text().splitlines():
    name, run, rc, secs, failing = (line.split("\t") + [""])[:5]
    f = files.setdefault(name, {"runs": 0, "failures": 0, "failed_runs": [], "seconds": []})
    f["runs"] += 1
    f["seconds"].append(int(secs))
    if rc != "0":
        f["failures"] += 1
        f["failed_runs"].append({"run": int(run), "exit": int(rc), "tests": failing.split()})
for f in files.values():
    s = sorted(f.pop("seconds"))
    f["seconds_min_median_max"] = [s[0], s[len(s) // 2], s[-1]]
Path(out).parent.mkdir(parents=True, exist_ok=True)
Path(out).write_text(json.dumps({"date": datetime.datetime.now(datetime.timezone.utc).isoformat(timespec="seconds"),
                                 "commit": commit, "cpu_hogs": int(hogs), "nice": int(nice), "files": files},
                                indent=2) + "\n")
EOF
fi
echo "$total_failed failed runs in all"
((total_failed == 0))
