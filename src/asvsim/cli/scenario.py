"""`asvsim scenario`: check and list scenario files.

asvsim scenario validate FILE_OR_NAME [--json]   # exit 0 and a summary, or 2 and the field error
asvsim scenario validate settings.json           # an AirSim settings.json (SimMode "Vessel")
asvsim scenario list                             # the bundled scenarios
"""

from __future__ import annotations

import argparse
import json
from typing import Any

from asvsim.sim import load_scenario
from asvsim.world.environments import list_scenarios


def register(subparsers: argparse._SubParsersAction) -> None:
    """Add the `scenario` subcommand."""
    p = subparsers.add_parser("scenario", help="validate or list scenario files", description=__doc__,
                              formatter_class=argparse.RawDescriptionHelpFormatter)  # fmt: skip
    sub = p.add_subparsers(dest="action", metavar="ACTION", required=True)
    v = sub.add_parser("validate", help="validate a scenario file (or bundled name)")
    v.add_argument("file", help="scenario file or bundled name")
    v.add_argument("--json", action="store_true", help="print the summary as JSON")
    v.set_defaults(func=validate)
    ls = sub.add_parser("list", help="list the bundled scenarios")
    ls.set_defaults(func=list_cmd)


def validate(args: argparse.Namespace) -> int:
    """Load the scenario (world built, vessels and traffic checked); errors name the field."""
    if str(args.file).lower().endswith(".json"):
        return _validate_settings(args)
    sc = load_scenario(args.file)
    summary: dict[str, Any] = {
        "name": sc.name,
        "hash": sc.scene.geometry_hash(),
        "objects": len(sc.scene.objects),
        "vessels": [{"name": v.name, "type": v.type} for v in sc.vessels],
        "traffic": None if sc.traffic is None else {"static": sc.traffic.static, "dynamic": sc.traffic.dynamic},
        "mode": sc.mode,
        "seed": sc.seed,
    }
    if args.json:
        print(json.dumps(summary))
    else:
        print(f"ok: {sc.name} ({len(sc.scene.objects)} objects, {len(sc.vessels)} vessel(s), "
              f"hash {summary['hash'][:16]})")  # fmt: skip
    return 0


def _validate_settings(args: argparse.Namespace) -> int:
    """An AirSim settings.json: vehicles, their sensors and cameras; unknown keys reported."""
    from asvsim.rpc.settings import load_settings

    st = load_settings(args.file)
    summary: dict[str, Any] = {
        "sim_mode": st.sim_mode,
        "clock_speed": st.clock_speed,
        "vessels": [
            {
                "name": v.name, "type": v.vehicle_type,
                "sensors": [s.name for s in v.sensors if s.enabled], "cameras": [c.name for c in v.cameras],
            }
            for v in st.vehicles
        ],
        "ignored_keys": list(st.ignored_keys),
        "unknown_keys": list(st.unknown_keys),
    }  # fmt: skip
    if args.json:
        print(json.dumps(summary))
    else:
        names = ", ".join(f"{v['name']} ({v['type']})" for v in summary["vessels"])
        print(f"ok: settings {st.sim_mode}, {len(st.vehicles)} vessel(s): {names}")
        if st.unknown_keys:
            print(f"  unknown keys (ignored): {', '.join(st.unknown_keys)}")
    return 0


def list_cmd(args: argparse.Namespace) -> int:
    """Print the bundled scenario names."""
    for name in list_scenarios():
        print(name)
    return 0
