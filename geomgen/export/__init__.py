"""Exporters: the only code that writes files.  Each format has its own module."""
