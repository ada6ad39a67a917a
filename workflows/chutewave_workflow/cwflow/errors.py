"""The one error of a study that cannot be expanded into runs."""


class StudyError(ValueError):
    """A study config that the schema accepts but that cannot be expanded into runs."""
