"""The one error the cocoapy readers raise."""


class CocoaReadError(ValueError):
    """A cocoa file that cannot be read: the message names the file and,
    where it applies, the line or the entry."""
