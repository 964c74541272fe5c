"""The built-in levels (JSON scene files), shipped inside the wheel and found with ``importlib.resources``."""
