"""Which half of the truck setting traps the straight-line cost: the controllers' limits or the plant?

The bench's `--actuator truck|ideal` switches both together. This runs one method on a world set
with the two halves crossed: the controller's model with or without the truck's rate limits
(`VehicleConfig(actuator_limits=...)`, which also sets the command stage's output limits) and
the plant with the truck's lag and limits or the paper's instant one. Straight-line cost, budget
512, one seeded run per world (seed --seed, every combination on the same seed: paired).

    .venv/bin/python tools/truck_limits_diagnosis.py --method uge --seed 0 \
        --worlds config/worlds/generated/mpc_train --out docs/results/truck_limits_diagnosis
"""

from __future__ import annotations

import argparse
import json
from pathlib import Path

import uge_mpc_ros.bench.mpc as mpc
from uge_mpc_ros.bench.runner import world_entries
from uge_mpc_ros.dynamics import VehicleConfig
from uge_mpc_ros.plant import PlantConfig

COMBOS = {
    "limits_off-plant_ideal": (False, False),  # the paper's setting
    "limits_on-plant_ideal": (True, False),
    "limits_off-plant_truck": (False, True),
    "limits_on-plant_truck": (True, True),  # the truck setting
}


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--method", default="uge")
    ap.add_argument("--seed", type=int, default=0)
    ap.add_argument("--worlds", nargs="+", default=["config/worlds/generated/mpc_train"])
    ap.add_argument("--combos", nargs="+", default=list(COMBOS), choices=list(COMBOS))
    ap.add_argument("--out", type=Path, default=Path("docs/results/truck_limits_diagnosis"))
    args = ap.parse_args()
    args.out.mkdir(parents=True, exist_ok=True)
    for combo in args.combos:
        limits, truck_plant = COMBOS[combo]

        def setup(_actuator: str, limits=limits, truck_plant=truck_plant):
            return VehicleConfig(actuator_limits=limits), PlantConfig() if truck_plant else PlantConfig.ideal()

        mpc.actuator_setup = setup
        rows = []
        for path, _world_set in world_entries(args.worlds):
            world_file = str(path)
            spec = {"method": args.method, "budget": 512, "seed": args.seed, "run": args.seed, "time_limit": 60.0,
                    "world_file": world_file, "world": Path(world_file).stem, "goal_distance": "euclidean"}
            row = mpc.run_trial(spec)
            row.pop("path")
            print(combo, args.method, args.seed, row["world"], row["success"], row["reason"], row["sim_time_s"],
                  row["loops"], flush=True)
            rows.append({"combo": combo, **row})
        (args.out / f"{args.method}_{combo}_seed{args.seed}.json").write_text(json.dumps(rows, indent=1))


if __name__ == "__main__":
    main()
