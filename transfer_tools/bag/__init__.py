"""MCAP bags in the rosbag2 conventions (write, read, recover), pure Python, no rclpy."""
from .errors import (
    BagError, BagNotFoundError, NothingToRecoverError, NotMcapError, TruncatedBagError,
    UnknownTypeError, WrongProfileError,
)
from .qos import QosProfile, qos_yaml
from .reader import BagMessage, BagReader, TopicInfo, check_bag, read_messages
from .recover import RecoveryReport, recover
from .schema import schema_text, type_hash
from .writer import BagWriter, WriterParams

__all__ = [
    "BagError", "BagMessage", "BagNotFoundError", "BagReader", "BagWriter", "NotMcapError",
    "NothingToRecoverError", "QosProfile", "RecoveryReport", "TopicInfo", "TruncatedBagError",
    "UnknownTypeError", "WriterParams", "WrongProfileError", "check_bag", "qos_yaml",
    "read_messages", "recover", "schema_text", "type_hash",
]
