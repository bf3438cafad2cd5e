"""Recording of the stack's topics into rosbag2 (MCAP) bags, and their repair. ROS-free."""

from .bag_writer import BagError, BagWriter, TopicRecord, reindex
from .msg_definitions import MessageDefinitionError, ros2msg_definition

__all__ = ["BagError", "BagWriter", "MessageDefinitionError", "TopicRecord", "reindex", "ros2msg_definition"]
