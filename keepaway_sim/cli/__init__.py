"""Command-line entry points of the simulator (render, benchmark)."""
