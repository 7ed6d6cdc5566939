"""eurocheck: railway bridge dynamics checked against the European and Polish codes."""

from importlib.metadata import PackageNotFoundError, version

try:
    __version__ = version("eurocheck")
except PackageNotFoundError:  # running from a source checkout that is not installed
    __version__ = "0.1.0+source"
