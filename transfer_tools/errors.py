"""Transfer-tool errors: one-line messages saying what was wrong and where (ValueError)."""
from transfer_tools.bag.errors import BagError


class TransferError(ValueError):
    """A transfer that cannot run as asked (base of the non-bag transfer errors)."""


class NoExperienceError(BagError):
    """A bag without (matching) experience topics."""


class MappingError(TransferError):
    """An inter-task mapping file that does not fit the tasks."""
