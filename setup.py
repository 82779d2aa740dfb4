"""ament_python package `keepaway`: the simulator, the keeper learners and the transfer tools."""
from glob import glob

from setuptools import find_packages, setup

PACKAGE = "keepaway"

# Console executables, installed into lib/keepaway/ so that `ros2 run keepaway NAME` finds them.
EXECUTABLES = {
    "render": "keepaway_sim.cli.render:main",
    "sim_benchmark": "keepaway_sim.cli.benchmark:main",
    "train": "keeper_agents.cli.train:main",
    "simulator": "keepaway_sim.ros.simulator_node:main",
    "keeper": "keeper_agents.ros.keeper_node:main",
    "recorder": "transfer_tools.ros.recorder_node:main",
    "bringup": "keepaway_sim.ros.bringup:main",
    "demo": "keepaway_sim.ros.demo:main",
    "transfer": "transfer_tools.cli.transfer:main",
    "collect": "transfer_tools.cli.collect:main",
    "recover": "transfer_tools.cli.recover:main",
    "replay": "transfer_tools.ros.replay_node:main",
    "offline_keeper": "keeper_agents.ros.offline_keeper:main",
    "experiment": "transfer_tools.experiments.cli:main",
}

setup(
    name=PACKAGE,
    version="0.1.0",
    packages=find_packages(include=["keepaway_sim*", "keeper_agents*", "transfer_tools*"]),
    package_data={
        "transfer_tools.methods": ["mappings/*.json"],
        "keepaway_sim.ros": ["fastdds_profile.xml"],
        "transfer_tools.experiments": ["scenarios/*.yaml", "scenarios/paper_scale/*.yaml"],
    },
    data_files=[
        ("share/ament_index/resource_index/packages", [f"resource/{PACKAGE}"]),
        (f"share/{PACKAGE}", ["package.xml"]),
        # scripts/install_ament_layout.py puts the same files there for the editable install.
        (f"share/{PACKAGE}/launch", sorted(glob("launch/*.launch.py"))),
        (f"share/{PACKAGE}/config", sorted(glob("config/*.yaml"))),
    ],
    install_requires=["setuptools"],
    zip_safe=True,
    maintainer="keepaway maintainers",
    maintainer_email="keepaway@example.org",
    description="RoboCup Keepaway testbed for representation transfer in reinforcement learning",
    license="Apache-2.0",
    # Ray runs experiment trials on a cluster (`experiment ... --ray ADDRESS`); pins in
    # requirements-ray.txt, which scripts/setup.sh installs unless KEEPAWAY_NO_RAY=1.
    extras_require={"test": ["pytest"], "ray": ["ray==2.61.0"]},
    entry_points={
        "console_scripts": [f"{name} = {target}" for name, target in EXECUTABLES.items()],
    },
)
