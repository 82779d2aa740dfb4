"""Command-line entry points of the transfer tools (transfer, collect, recover)."""
