"""Gymnasium environments of asvsim (registered under the `asvsim/` namespace on import).

======================================  =====================================================
id                                      task
======================================  =====================================================
asvsim/PortNavigation-v0                the paper's RL experiment (Sec. V-B2, Table 5): rear
                                        thruster only, thrust [0, 0.7], angle [0.48, 0.52]
asvsim/PortNavigation-Bow-v0            + sideways bow thrust in [-0.5, 0.5]
asvsim/PortNavigation-Reverse-v0        rear thrust in [-0.7, 0.7]
asvsim/PortNavigation-Extended-v0       bow and reverse
asvsim/PortNavigation-Randomized-v0     paper actions, randomised mass, damping, current, wind
asvsim/ShipSim-v0                       the original repository's `ship-sim-v0` (57-dim obs)
asvsim/Encounter-v0                     own ship vs 1-3 targets from the COLREG encounter
                                        suites; reward with COLREG terms (`envs.encounter`)
======================================  =====================================================

    import gymnasium as gym
    import asvsim.envs  # registers the ids
    env = gym.make("asvsim/PortNavigation-v0")
    venv = gym.make_vec("asvsim/PortNavigation-v0", num_envs=64, vectorization_mode="vector_entry_point")

`make_vec(..., vectorization_mode="vector_entry_point")` gives `PortNavigationVectorEnv` (for
Encounter-v0 `EncounterVectorEnv`), the native batch (the world core with N worlds); "sync" /
"async" wrap single environments as usual.
"""

from __future__ import annotations

import gymnasium as gym

PORT_NAVIGATION_IDS: dict[str, str] = {
    "asvsim/PortNavigation-v0": "paper",
    "asvsim/PortNavigation-Bow-v0": "bow",
    "asvsim/PortNavigation-Reverse-v0": "reverse",
    "asvsim/PortNavigation-Extended-v0": "extended",
    "asvsim/PortNavigation-Randomized-v0": "randomized",
}
SHIPSIM_ID = "asvsim/ShipSim-v0"
ENCOUNTER_ID = "asvsim/Encounter-v0"
ENV_IDS: tuple[str, ...] = (*PORT_NAVIGATION_IDS, SHIPSIM_ID, ENCOUNTER_ID)


def register_envs() -> None:
    """Register every id (idempotent)."""
    for env_id, variant in PORT_NAVIGATION_IDS.items():
        if env_id in gym.registry:
            continue
        gym.register(
            id=env_id,
            entry_point="asvsim.envs.port_navigation:PortNavigationEnv",
            vector_entry_point="asvsim.envs.vector:make_vector_env",
            kwargs={"variant": variant},
        )
    if SHIPSIM_ID not in gym.registry:
        gym.register(id=SHIPSIM_ID, entry_point="asvsim.envs.ship_sim:ShipSimEnv")
    if ENCOUNTER_ID not in gym.registry:
        gym.register(id=ENCOUNTER_ID, entry_point="asvsim.envs.encounter:EncounterEnv",
                     vector_entry_point="asvsim.envs.encounter_vector:make_encounter_vector_env")


register_envs()

__all__ = ["ENCOUNTER_ID", "ENV_IDS", "PORT_NAVIGATION_IDS", "SHIPSIM_ID", "register_envs"]
