"""Experience tuples: the table and its bag I/O, and collecting them by playing in-process."""
