"""The parameter files shipped in share/keepaway/config: one per node, with the defaults."""
from __future__ import annotations

HEADER = ("{what}: its ROS parameters with their defaults (written by "
          "scripts/write_param_files.py).\n"
          "Use: ros2 run keepaway {exe} --ros-args --params-file "
          "$(ros2 pkg prefix keepaway)/share/keepaway/config/{file}\n"
          "An explicit command-line flag wins over a value from this file.")


def _specs() -> dict:
    from keeper_agents.ros import keeper_node as K
    from keeper_agents.ros import offline_keeper as O
    from keepaway_sim.ros import simulator_node as S
    from transfer_tools.ros import recorder_node as R
    from transfer_tools.ros import replay_node as P
    # file -> (what, executable, node key, config class, rules, kinds, fields only commented)
    return {
        "simulator.yaml": ("The simulator node", "simulator", f"/{S.NODE}", S.SimConfig,
                           S.RULES, None, ()),
        "keeper.yaml": ("Every keeper node (/** : each keeper names itself by its agent)",
                        "keeper", "/**", K.KeeperConfig, K.RULES, None, ("agent",)),
        "recorder.yaml": ("The recorder node", "recorder", f"/{R.NODE}", R.RecorderConfig,
                          R.RULES, None, ()),
        "replay.yaml": ("The replay node (set bag)", "replay", f"/{P.NODE}", P.ReplayConfig,
                        P.RULES, None, ()),
        "offline_keeper.yaml": ("The offline keeper node", "offline_keeper", "/**",
                                O.OfflineConfig, O.RULES, O.KINDS, ()),
    }


PARAM_FILES = ("simulator.yaml", "keeper.yaml", "recorder.yaml", "replay.yaml",
               "offline_keeper.yaml")


def render(name: str) -> str:
    """The text of config/<name>."""
    from keepaway_sim.ros.node_params import params_yaml
    what, exe, key, cls, rules, kinds, skip = _specs()[name]
    return params_yaml(key, cls, rules, kinds, skip,
                       HEADER.format(what=what, exe=exe, file=name))
