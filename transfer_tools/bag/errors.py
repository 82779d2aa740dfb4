"""Bag errors: one-line messages that name the file and what is wrong with it."""


class BagError(ValueError):
    """A bag file that cannot be used as asked (base of the bag errors)."""


class BagNotFoundError(BagError):
    """The bag file does not exist."""


class NotMcapError(BagError):
    """The file is not an MCAP file (bad magic or header)."""


class WrongProfileError(BagError):
    """The MCAP file is not of the `ros2` profile."""


class TruncatedBagError(BagError):
    """The MCAP file has no summary/footer: cut short or never closed; recover it first."""


class UnknownTypeError(BagError):
    """A message type whose .msg definition is not installed."""


class NothingToRecoverError(BagError):
    """A damaged bag without a single finished chunk."""


class CorruptBagError(BagError):
    """Damaged MCAP data (CRC mismatch, undecompressable chunk, broken record); recover it."""
