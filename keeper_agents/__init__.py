"""keeper_agents: Keepaway keeper learners (cmac, cmac2d, rbf, nn, neat) behind one interface,
the SMDP keeper wrapper and the in-process trainer. numpy / numba / torch / neat-python, no ROS.
"""

from keeper_agents.checkpoint import CheckpointError
from keeper_agents.representations import (
    REGISTRY, Representation, ValueRepresentation, load_representation, make_representation,
    representation_class)
from keeper_agents.smdp_keeper import SmdpKeeper

__all__ = ["REGISTRY", "CheckpointError", "Representation", "SmdpKeeper", "ValueRepresentation",
           "load_representation", "make_representation", "representation_class"]
