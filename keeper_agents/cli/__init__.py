"""Command-line entry points (thin: argument parsing around the trainer and curve tools)."""
