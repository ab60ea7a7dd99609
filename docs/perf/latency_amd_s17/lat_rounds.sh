#!/bin/bash
# The rounds of docs/performance.md "Sessions 17-18": this checkout ("new") against an older commit
# ("old", checked out at OLD_TREE, e.g. `git worktree add --detach ../old ba9fe7b`), 1|2 threads,
# back to back (period 0) and paced (0.1 s). Run from the repository root on an idle machine.
set -e
new=$(pwd); old=${OLD_TREE:?set OLD_TREE to the checkout of the older commit}
out=$new/docs/perf/latency_amd_s17
for r in ${ROUNDS:-1 2 3}; do
  for code in new old; do
    if [ $code = new ]; then src=$new; else src=$old; fi
    for t in 1 2; do
      for p in 0 0.1; do
        # PYTHONPATH and the working directory pick the package of that checkout
        (cd "$src" && PYTHONPATH="$src" "$new/.venv/bin/uge-mpc" latency --methods uge,mppi \
          --budgets 512,2048 --repeat 100 --threads $t --period $p \
          --json "$out/lat_r${r}_${code}_t${t}_p${p}.json" > /dev/null)
        echo "round $r $code threads $t period $p done $(date +%T)"
      done
    done
  done
done
