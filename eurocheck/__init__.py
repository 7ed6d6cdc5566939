"""eurocheck: railway bridge dynamics checked against the European and Polish codes."""

__version__ = "0.1.0"
