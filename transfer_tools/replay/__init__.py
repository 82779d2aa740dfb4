"""Replaying bags: the replay schedule and recorded episodes as renderer snapshots."""
