"""Simulated time: one Keepaway cycle is the soccer server's simulator_step, 100 ms."""

CYCLE_S = 0.1  # seconds of simulated time per cycle
CYCLES_PER_HOUR = 36_000  # cycles per simulated hour
