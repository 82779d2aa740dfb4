"""Keeper representations (learning method + function approximator) behind one interface."""

from keeper_agents.representations.base import Representation, ValueRepresentation
from keeper_agents.representations.registry import (
    REGISTRY, load_representation, make_representation, representation_class)

__all__ = ["REGISTRY", "Representation", "ValueRepresentation", "load_representation",
           "make_representation", "representation_class"]
