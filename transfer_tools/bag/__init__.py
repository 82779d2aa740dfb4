"""rosbag2 bags with MCAP storage (write, read, recover), pure Python, no rclpy."""
from .errors import (
    BagError, BagNotFoundError, CorruptBagError, NothingToRecoverError, NotMcapError,
    TruncatedBagError, UnknownTypeError, WrongProfileError,
)
from .layout import BagPaths, find_bag
from .qos import QosProfile, qos_yaml
from .reader import BagMessage, BagReader, TopicInfo, check_bag, read_messages
from .recover import RecoveryReport, recover
from .schema import schema_text, type_hash
from .writer import BagWriter, WriterParams

__all__ = [
    "BagError", "BagMessage", "BagNotFoundError", "BagPaths", "BagReader", "BagWriter",
    "CorruptBagError", "NotMcapError", "NothingToRecoverError", "QosProfile", "RecoveryReport",
    "TopicInfo", "TruncatedBagError", "UnknownTypeError", "WriterParams", "WrongProfileError",
    "check_bag", "find_bag", "qos_yaml", "read_messages", "recover", "schema_text", "type_hash",
]
