"""The one error of bad input: a scene (or a file it names) that cannot be run."""


class SceneError(ValueError):
    """An invalid scene: the message names the key and the allowed values."""
